#pragma once
// The τ_c* scaling collapse (section 3.3, figure scale_P_eta): P* τ_c*^{4/5} and η* τ_c*^{6/5}
// as functions of (φ_J − φ)/τ_c*^{2/5} fall on one master curve. φ_J (and, with
// --free-exponents, the exponents) are found by minimising the residual of all scaled points
// to a smooth master curve fitted jointly with them:
//   ln y = Σ_k c_k t^k,  t = (asinh(x/x0) − s_mid)/s_half,
// asinh because the master curve is smooth through x = 0 (φ = φ_J at finite τ_c*) and a
// power law (ln y ∝ −2 ln x for P*) at large x, where asinh(x) ≈ ln 2x. The degree is chosen
// by BIC. Residuals are in ln y with σ(ln y) = σ_y/y.

#include <string>

#include <nlohmann/json.hpp>

#include "fits/fits.hpp"

namespace jamflow::fits {

nlohmann::json fit_collapse(const Table& table, const FitRequest& request);

/// The master curve sampled over the scaled x range of the fit: columns x, master.
std::string collapse_plot_csv(const nlohmann::json& fit_result, int samples);

}  // namespace jamflow::fits
