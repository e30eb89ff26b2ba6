add_library(jamflow_fits
  fits_stub.cpp)
target_include_directories(jamflow_fits PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_fits
  PUBLIC nlohmann_json::nlohmann_json jamflow_options
  PRIVATE GSL::gsl Eigen3::Eigen fmt::fmt)
