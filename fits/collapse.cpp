// Scaling collapse: scaled points, master curve, starting values by scan, the joint fit.
#include "fits/collapse.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "fits/fit_result.hpp"
#include "fits/least_squares.hpp"
#include "fits/master_curve.hpp"
#include "fits/series.hpp"
#include "fits/table_numbers.hpp"

namespace jamflow::fits {
namespace {

struct Points {
  std::vector<double> phi, tau, y, err;
  std::vector<double> ln_tau, ln_y, sigma;  // σ(ln y) = σ_y / y
  std::size_t dropped = 0;                  // y ≤ 0 or τ ≤ 0: no logarithm
  bool errors_given = true;
  double lo = 0, hi = 0;
  std::size_t size() const { return phi.size(); }
};

Points read_points(const Table& table, const FitRequest& r, const std::string& y) {
  const Series s = read_series(table, r.x, y, r.err, r.window);
  if (!table.has(r.tau_col))
    throw FitInputError(fmt::format("--tau-col: column '{}' not in the table", r.tau_col));
  const std::size_t jt = static_cast<std::size_t>(
      std::find(table.columns.begin(), table.columns.end(), r.tau_col) - table.columns.begin());
  Points p;
  p.errors_given = s.errors_given;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto tau = parse_number(table.rows[s.rows[i]][jt]);
    if (!tau)
      throw FitInputError(fmt::format("column '{}', row {}: '{}' is not a number", r.tau_col,
                                      s.rows[i] + 1, table.rows[s.rows[i]][jt]));
    if (!(s.y[i] > 0) || !(*tau > 0)) {
      ++p.dropped;
      continue;
    }
    p.phi.push_back(s.x[i]);
    p.tau.push_back(*tau);
    p.y.push_back(s.y[i]);
    p.err.push_back(s.err[i]);
    p.ln_tau.push_back(std::log(*tau));
    p.ln_y.push_back(std::log(s.y[i]));
    p.sigma.push_back(s.err[i] / s.y[i]);
  }
  if (p.size() > 0) {
    p.lo = *std::min_element(p.phi.begin(), p.phi.end());
    p.hi = *std::max_element(p.phi.begin(), p.phi.end());
  }
  return p;
}

double scaled_x(double phi_J, double phi, double ln_tau, double xe) {
  return (phi_J - phi) * std::exp(-xe * ln_tau);
}

// Master curve for trial φ_J and x exponent: x0 = median |x|, breakpoints spanning the data.
MasterCurve master_for(const Points& p, double phi_J, double xe, int n_breaks) {
  std::vector<double> ax;
  for (std::size_t i = 0; i < p.size(); ++i) ax.push_back(std::abs(scaled_x(phi_J, p.phi[i], p.ln_tau[i], xe)));
  std::nth_element(ax.begin(), ax.begin() + ax.size() / 2, ax.end());
  const double x0 = std::max(ax[ax.size() / 2], 1e-12);
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double s = std::asinh(scaled_x(phi_J, p.phi[i], p.ln_tau[i], xe) / x0);
    smin = std::min(smin, s), smax = std::max(smax, s);
  }
  return MasterCurve(x0, smin, smax, n_breaks);
}

// For fixed φ_J and exponents the master curve is linear in its coefficients.
double linear_master(const Points& p, double phi_J, double ye, double xe, const MasterCurve& m,
                     std::vector<double>& coef) {
  const std::size_t n = p.size(), k = m.n_coefficients();
  Eigen::MatrixXd A(n, k);
  Eigen::VectorXd b(n);
  std::vector<double> B;
  for (std::size_t i = 0; i < n; ++i) {
    m.basis(scaled_x(phi_J, p.phi[i], p.ln_tau[i], xe), B, nullptr);
    for (std::size_t j = 0; j < k; ++j) A(i, j) = B[j] / p.sigma[i];
    b(i) = (p.ln_y[i] + ye * p.ln_tau[i]) / p.sigma[i];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  coef.assign(c.data(), c.data() + k);
  return (A * c - b).squaredNorm();
}

}  // namespace

nlohmann::json fit_collapse(const Table& table, const FitRequest& request) {
  const std::string y = request.y.empty() ? "P_star" : request.y;
  std::map<std::string, double> fixed = request.fixed;
  for (const auto& [k, v] : fixed) {
    (void)v;
    if (k != "phi_J" && k != "y_exponent" && k != "x_exponent" && k != "breakpoints")
      throw FitInputError(fmt::format("--fix {}: collapse has phi_J, y_exponent, x_exponent, breakpoints", k));
  }
  // Theory exponents (section 3.3): P* τ^{4/5}, η* τ^{6/5}, x = |Φ|/τ^{2/5}.
  double ye0 = 0, xe0 = 0.4;
  bool ye_known = true;
  if (fixed.count("y_exponent")) ye0 = fixed["y_exponent"];
  else if (y == "P_star") ye0 = 0.8;
  else if (y == "eta_star") ye0 = 1.2;
  else ye_known = false;
  if (!ye_known && !request.free_exponents)
    throw FitInputError(fmt::format("collapse of '{}': give --fix y_exponent=... or "
                                    "--free-exponents (4/5 and 6/5 are known only for P_star "
                                    "and eta_star)", y));
  if (!ye_known) ye0 = 1.0;
  if (fixed.count("x_exponent")) xe0 = fixed["x_exponent"];

  const Points p = read_points(table, request, y);
  std::set<double> taus(p.tau.begin(), p.tau.end());
  if (taus.size() < 2)
    throw FitInputError(fmt::format("collapse needs points at two or more values of '{}' (found {})",
                                    request.tau_col, taus.size()));
  const bool free_ye = request.free_exponents && !fixed.count("y_exponent");
  const bool free_xe = request.free_exponents && !fixed.count("x_exponent");
  const std::size_t n = p.size();

  // Starting values: scan φ_J (unless fixed) and the number of breakpoints, the master
  // curve linear at each; the number of breakpoints by BIC.
  const double span = std::max(p.hi - p.lo, 1e-3);
  const int fixed_breaks = fixed.count("breakpoints") ? static_cast<int>(fixed["breakpoints"]) : 0;
  // A spline with b breakpoints has b + 2 coefficients; keep at least 5 degrees of freedom.
  const int max_breaks = fixed_breaks ? fixed_breaks : std::min<int>(10, static_cast<int>(n) - 8);
  const int min_breaks = fixed_breaks ? fixed_breaks : 2;
  if (max_breaks < 2 || max_breaks < min_breaks)
    throw FitError(fmt::format("too few points for a collapse: {} (need at least 10)", n));
  double best_bic = std::numeric_limits<double>::infinity(), start_phi = 0;
  int n_breaks = min_breaks;
  for (int nb = min_breaks; nb <= max_breaks; ++nb) {
    const int steps = fixed.count("phi_J") ? 1 : 301;
    for (int k = 0; k < steps; ++k) {
      const double phi_J = fixed.count("phi_J") ? fixed["phi_J"] : p.lo + 1.5 * span * k / (steps - 1);
      std::vector<double> c;
      const double c2 = linear_master(p, phi_J, ye0, xe0, master_for(p, phi_J, xe0, nb), c);
      const double bic = c2 + (nb + 3) * std::log(static_cast<double>(n));
      if (bic < best_bic) best_bic = bic, start_phi = phi_J, n_breaks = nb;
    }
  }
  const MasterCurve m = master_for(p, start_phi, xe0, n_breaks);
  std::vector<double> coef;
  linear_master(p, start_phi, ye0, xe0, m, coef);

  Problem pr;
  pr.names = {"phi_J", "y_exponent", "x_exponent"};
  pr.start = {start_phi, ye0, xe0};
  for (std::size_t k = 0; k < coef.size(); ++k) {
    pr.names.push_back(fmt::format("c{}", k));
    pr.start.push_back(coef[k]);
  }
  const std::size_t np = pr.names.size();
  pr.lower.assign(np, std::nullopt);
  pr.fixed.assign(np, false);
  pr.fixed[0] = fixed.count("phi_J") > 0;
  pr.fixed[1] = !free_ye;
  pr.fixed[2] = !free_xe;
  pr.n_residuals = n;
  pr.eval = [&p, &m, np](const std::vector<double>& q, std::vector<double>& r, std::vector<double>* J) {
    r.assign(p.size(), 0.0);
    if (J) J->assign(p.size() * np, 0.0);
    std::vector<double> B, dB;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double x = scaled_x(q[0], p.phi[i], p.ln_tau[i], q[2]);
      m.basis(x, B, &dB);
      double P = 0, dP = 0;  // ln y of the master curve and its derivative in s
      for (std::size_t k = 0; k < B.size(); ++k) P += q[3 + k] * B[k], dP += q[3 + k] * dB[k];
      const double s = p.sigma[i];
      r[i] = (p.ln_y[i] + q[1] * p.ln_tau[i] - P) / s;
      if (!J) continue;
      double* row = J->data() + i * np;
      const double dr_dx = -dP * m.ds_dx(x) / s;
      row[0] = dr_dx * std::exp(-q[2] * p.ln_tau[i]);  // ∂x/∂φ_J = τ^{−x_exponent}
      row[1] = p.ln_tau[i] / s;
      row[2] = dr_dx * (-x * p.ln_tau[i]);            // ∂x/∂x_exponent = −x ln τ
      for (std::size_t k = 0; k < B.size(); ++k) row[3 + k] = -B[k] / s;
    }
  };
  const Solution sol = solve(pr);

  std::map<std::string, double> shown_fixed;
  for (std::size_t i = 0; i < 3; ++i)
    if (pr.fixed[i]) shown_fixed[pr.names[i]] = pr.start[i];
  nlohmann::json all;
  add_solution(all, pr.names, sol, decide_error_scaling(sol.chi2, sol.dof, p.errors_given), shown_fixed);
  nlohmann::json out;
  out["model"] = "collapse";
  out["columns"] = {{"x", request.x}, {"y", y}, {"tau", request.tau_col}};
  out["x"] = request.x;
  out["y"] = y;
  for (const char* k : {"phi_J", "y_exponent", "x_exponent", "chi2", "dof", "chi2_dof", "p_value",
                        "iterations", "errors_scaled"})
    out[k] = all[k];
  nlohmann::json cov = nlohmann::json::array();
  for (int a = 0; a < 3; ++a) {
    cov.push_back(nlohmann::json::array());
    for (int b = 0; b < 3; ++b) cov.back().push_back(all["covariance"]["matrix"][a][b]);
  }
  out["covariance"] = {{"names", {"phi_J", "y_exponent", "x_exponent"}}, {"matrix", cov}};
  std::vector<double> c(sol.value.begin() + 3, sol.value.end());
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = scaled_x(sol.value[0], p.phi[i], p.ln_tau[i], sol.value[2]);
    xmin = std::min(xmin, x), xmax = std::max(xmax, x);
    const double d = p.ln_y[i] + sol.value[1] * p.ln_tau[i] - m.ln_y(c, x);
    ss += d * d;
  }
  // Collapse quality: the rms scatter of ln(scaled y) about the master curve, i.e. the
  // typical fractional distance of a point from the master curve.
  out["collapse_quality"] = {{"rms_ln_residual", std::sqrt(ss / n)}, {"chi2_dof", sol.chi2_dof()}};
  out["master_curve"] = {
      {"form", "ln y = cubic B-spline in s = asinh(x/x0) on uniform breakpoints, linear beyond them"},
      {"x0", m.x0()}, {"breakpoints", m.breakpoints()}, {"coefficients", c},
      {"x_range", {xmin, xmax}}};
  out["n_points"] = n;
  out["n_tau"] = taus.size();
  out["tau_values"] = std::vector<double>(taus.begin(), taus.end());
  out["window"] = {p.lo, p.hi};
  out["window_selection"] = request.window ? "explicit" : "all points (collapse has no automatic window)";
  out["points_dropped"] = p.dropped;
  return out;
}

namespace {

MasterCurve master_of(const nlohmann::json& r) {
  const auto& mc = r.at("master_curve");
  const auto br = mc.at("breakpoints").get<std::vector<double>>();
  return MasterCurve(mc.at("x0").get<double>(), br.front(), br.back(), static_cast<int>(br.size()));
}

}  // namespace

std::string collapse_plot_csv(const nlohmann::json& r, int samples) {
  const MasterCurve m = master_of(r);
  const auto c = r.at("master_curve").at("coefficients").get<std::vector<double>>();
  const double lo = r.at("master_curve").at("x_range").at(0).get<double>();
  const double hi = r.at("master_curve").at("x_range").at(1).get<double>();
  std::string csv = "x,master\n";
  for (int i = 0; i < samples; ++i) {
    const double x = lo + (hi - lo) * i / std::max(samples - 1, 1);
    csv += fmt::format("{},{}\n", x, std::exp(m.ln_y(c, x)));
  }
  return csv;
}

std::vector<CollapsedPoint> collapsed_table(const Table& table, const FitRequest& request,
                                            const nlohmann::json& r) {
  if (!r.contains("master_curve") || r.value("model", "") != "collapse")
    throw FitInputError("collapsed_table: the fit result is not a collapse fit");
  FitRequest q = request;
  q.window = std::make_pair(r.at("window").at(0).get<double>(), r.at("window").at(1).get<double>());
  const Points p = read_points(table, q, r.at("columns").at("y").get<std::string>());
  const MasterCurve m = master_of(r);
  const auto c = r.at("master_curve").at("coefficients").get<std::vector<double>>();
  const double phi_J = r.at("phi_J").at("value").get<double>();
  const double ye = r.at("y_exponent").at("value").get<double>();
  const double xe = r.at("x_exponent").at("value").get<double>();
  std::vector<CollapsedPoint> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    CollapsedPoint cp;
    cp.phi = p.phi[i];
    cp.tau_c = p.tau[i];
    cp.x = scaled_x(phi_J, p.phi[i], p.ln_tau[i], xe);
    const double f = std::exp(ye * p.ln_tau[i]);
    cp.y = p.y[i] * f;
    cp.y_err = p.err[i] * f;
    cp.master = std::exp(m.ln_y(c, cp.x));
    out.push_back(cp);
  }
  return out;
}

std::string collapsed_table_csv(const Table& table, const FitRequest& request, const nlohmann::json& r) {
  std::string csv = "phi,tau_c,x,y,y_err,master\n";
  for (const auto& p : collapsed_table(table, request, r))
    csv += fmt::format("{},{},{},{},{},{}\n", p.phi, p.tau_c, p.x, p.y, p.y_err, p.master);
  return csv;
}

}  // namespace jamflow::fits
