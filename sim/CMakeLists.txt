add_library(jamflow_sim
  parameters.cpp
  derived_quantities.cpp
  restitution_calibration.cpp
  neighbour_list.cpp
  pair_forces.cpp
  step_team.cpp
  thread_split.cpp
  integrator.cpp
  preparation.cpp
  overlap_removal.cpp
  block_average.cpp
  sampler.cpp
  hdf5_file.cpp
  checkpoint.cpp
  result_file.cpp
  run.cpp)
target_include_directories(jamflow_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_sim
  PUBLIC nlohmann_json::nlohmann_json jamflow_options
  PRIVATE jamflow_hdf5 jamflow_version GSL::gsl fmt::fmt OpenMP::OpenMP_CXX)
# On x86-64, an AVX build of the pair loop as well (chosen at run time when the CPU has AVX).
# -mavx alone adds no FMA, so both builds do the same IEEE operations and give the same bits.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(jamflow_sim PRIVATE pair_forces_avx.cpp)
  set_source_files_properties(pair_forces_avx.cpp PROPERTIES COMPILE_OPTIONS -mavx)
  target_compile_definitions(jamflow_sim PRIVATE JAMFLOW_AVX_CLONES=1)
endif()
