#pragma once
// The τ_c* scaling collapse (section 3.3, figure scale_P_eta): P* τ_c*^{4/5} and η* τ_c*^{6/5}
// as functions of (φ_J − φ)/τ_c*^{2/5} fall on one master curve. φ_J (and, with
// --free-exponents, the exponents) are found by minimising the residual of all scaled points
// to a smooth master curve fitted jointly with them: ln y as a cubic B-spline in
// s = asinh(x/x0) (master_curve.hpp), its number of breakpoints chosen by BIC at the start.
// Residuals are in ln y with σ(ln y) = σ_y/y. Points with y ≤ 0 are dropped (no logarithm).

#include <string>

#include <nlohmann/json.hpp>

#include "fits/fits.hpp"

namespace jamflow::fits {

nlohmann::json fit_collapse(const Table& table, const FitRequest& request);

/// The master curve sampled over the scaled x range of the fit: columns x, master.
std::string collapse_plot_csv(const nlohmann::json& fit_result, int samples);

}  // namespace jamflow::fits
