add_library(jamflow_sim
  engine_stub.cpp)
target_include_directories(jamflow_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_sim
  PUBLIC nlohmann_json::nlohmann_json jamflow_options
  PRIVATE jamflow_hdf5 jamflow_version GSL::gsl fmt::fmt OpenMP::OpenMP_CXX)
