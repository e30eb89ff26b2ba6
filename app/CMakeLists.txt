add_executable(jamflow
  main.cpp
  not_implemented.cpp
  cmd_sim.cpp
  cmd_campaign.cpp
  cmd_fit.cpp
  cmd_report.cpp)
target_link_libraries(jamflow PRIVATE jamflow_reports jamflow_fits jamflow_campaign jamflow_sim
                      jamflow_version jamflow_options CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# The binary sits at the top of the build tree, where the README and tests expect it.
set_target_properties(jamflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Where reproduce-paper finds the shipped campaigns (overridable at run time with the
# JAMFLOW_CAMPAIGNS_DIR environment variable).
target_compile_definitions(jamflow PRIVATE JAMFLOW_CAMPAIGNS_DIR="${CMAKE_SOURCE_DIR}/campaigns")
