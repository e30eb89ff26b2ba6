#pragma once
// The JSON shape shared by every model (DESIGN.md §6): each parameter {"value","err"} under
// its name, chi2_dof, n_points, window, and the error-scaling decision.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fits/least_squares.hpp"

namespace jamflow::fits {

/// Writes the parameters of `s` (errors scaled by `scaling.factor` when scaling.scaled),
/// chi2, dof, chi2_dof, p_value, iterations, errors_scaled and the covariance (scaled the
/// same way) into `out`. Parameters named in `fixed` get "fixed": true and err 0.
void add_solution(nlohmann::json& out, const std::vector<std::string>& names, const Solution& s,
                  const ErrorScaling& scaling, const std::map<std::string, double>& fixed);

/// {"value": v, "err": e}.
nlohmann::json value_err(double value, double err);

}  // namespace jamflow::fits
