add_library(jamflow_fits
  theory.cpp
  table.cpp
  series.cpp
  least_squares.cpp
  power_law_fit.cpp
  window_selection.cpp
  fit_result.cpp
  law_models.cpp
  master_curve.cpp
  collapse.cpp
  crossover.cpp
  fit.cpp)
target_include_directories(jamflow_fits PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_fits
  PUBLIC nlohmann_json::nlohmann_json jamflow_options
  PRIVATE GSL::gsl Eigen3::Eigen fmt::fmt)
