add_library(jamflow_sim
  parameters.cpp
  derived_quantities.cpp
  restitution_calibration.cpp
  neighbour_list.cpp
  pair_forces.cpp
  pair_forces_avx.cpp
  integrator.cpp
  preparation.cpp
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
# The AVX build of the pair loop (chosen at run time when the CPU has AVX). -mavx alone adds
# no FMA, so both builds do the same IEEE operations and give the same bits.
set_source_files_properties(pair_forces_avx.cpp PROPERTIES COMPILE_OPTIONS -mavx)
