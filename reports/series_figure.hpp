#pragma once
// The figures that plot a measured quantity against φ (or φ_J − φ, or the collapse
// abscissa), one series per τ_c* or e, with the theory curves of their captions.

#include <string>
#include <vector>

#include "fits/fits.hpp"
#include "reports/figure_catalog.hpp"
#include "reports/figure_table.hpp"
#include "reports/fit_plan.hpp"

namespace jamflow::reports {

/// Builds the table of a FigureKind::series figure from its campaign table. `fits` holds
/// every fit of the report (the figure draws those of spec.fits_from). Choices the reader
/// must know (a fallback φ_J, a fit that is missing) are appended to `notes`.
FigureTable build_series_figure(const FigureSpec& spec, const fits::Table& table,
                                const std::vector<FitRecord>& fits,
                                std::vector<std::string>& notes);

}  // namespace jamflow::reports
