#pragma once
// The gnuplot script of a figure: one panel per paper panel (multiplot), log axes where the
// paper uses them, error bars on measured points, legends with the parameter values. It
// reads <stem>.dat (FigureTable::to_gnuplot_data) and writes <stem>.png and <stem>.svg.

#include <filesystem>
#include <string>

#include "reports/figure_catalog.hpp"
#include "reports/figure_table.hpp"

namespace jamflow::reports {

std::string gnuplot_script(const FigureSpec& spec, const FigureTable& table,
                           const std::string& title);

/// "gnuplot 5.4 patchlevel 4", or empty when gnuplot is not on PATH.
std::string gnuplot_version();

/// Runs `gnuplot <stem>.gp` in `dir`; the script writes <stem>.png.tmp and <stem>.svg.tmp,
/// renamed into place here. Returns an empty string on success, else what went wrong.
std::string render_figure(const std::filesystem::path& dir, const std::string& stem);

}  // namespace jamflow::reports
