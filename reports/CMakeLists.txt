add_library(jamflow_reports
  reports_stub.cpp)
target_include_directories(jamflow_reports PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_reports
  PUBLIC jamflow_campaign jamflow_fits jamflow_options
  PRIVATE jamflow_sim jamflow_version nlohmann_json::nlohmann_json Eigen3::Eigen fmt::fmt)
