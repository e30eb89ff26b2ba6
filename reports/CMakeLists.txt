add_library(jamflow_reports
  atomic_file.cpp
  campaign_data.cpp
  figure_catalog.cpp
  figure_outputs.cpp
  figure_table.cpp
  fit_plan.cpp
  fitted_values.cpp
  gnuplot_script.cpp
  phase_diagram.cpp
  profile_figure.cpp
  report.cpp
  report_document.cpp
  report_sections.cpp
  run_statistics.cpp
  series_figure.cpp
  theory_curves.cpp)
target_include_directories(jamflow_reports PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(jamflow_reports
  PUBLIC jamflow_campaign jamflow_fits jamflow_options
  PRIVATE jamflow_sim jamflow_version nlohmann_json::nlohmann_json Eigen3::Eigen fmt::fmt)
