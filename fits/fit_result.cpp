#include "fits/fit_result.hpp"

namespace jamflow::fits {

nlohmann::json value_err(double value, double err) { return {{"value", value}, {"err", err}}; }

void add_solution(nlohmann::json& out, const std::vector<std::string>& names, const Solution& s,
                  const ErrorScaling& scaling, const std::map<std::string, double>& fixed) {
  const double f = scaling.scaled ? scaling.factor : 1.0;
  const std::size_t np = names.size();
  for (std::size_t i = 0; i < np; ++i) {
    auto p = value_err(s.value[i], s.err[i] * f);
    if (fixed.count(names[i])) p["fixed"] = true;
    out[names[i]] = p;
  }
  out["chi2"] = s.chi2;
  out["dof"] = s.dof;
  out["chi2_dof"] = s.chi2_dof();
  out["p_value"] = chi2_p_value(s.chi2, s.dof);
  out["iterations"] = s.iterations;
  out["errors_scaled"] = {{"scaled", scaling.scaled}, {"factor", f}, {"reason", scaling.reason}};
  nlohmann::json m = nlohmann::json::array();
  for (std::size_t a = 0; a < np; ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t b = 0; b < np; ++b) row.push_back(s.cov[a * np + b] * f * f);
    m.push_back(row);
  }
  out["covariance"] = {{"names", names}, {"matrix", m}};
}

}  // namespace jamflow::fits
