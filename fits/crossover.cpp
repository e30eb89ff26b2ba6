// Crossover density between the −1 and OH laws: split search, crossing point, bootstrap.
#include "fits/crossover.hpp"

#include <fmt/format.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <set>

#include "fits/fit_result.hpp"
#include "fits/power_law_fit.hpp"
#include "fits/series.hpp"
#include "fits/table_numbers.hpp"

namespace jamflow::fits {
namespace {

constexpr std::size_t min_part = 3;  // two parameters per law, one degree of freedom

struct Law {
  double crit = 0, c = 0, exponent = 1, chi2 = 0;
  int dof = 0;
  double crit_err = 0, c_err = 0;
  double operator()(double phi) const { return divergence(phi, crit, c, exponent); }
};

struct Split {
  Law minus1, oh;
  double last_minus1 = 0, first_oh = 0;  // densities bounding the gap
  double phi_cross = 0;
  std::size_t n_minus1 = 0, n_oh = 0;
};

Law fit_law_part(const Series& s, double exponent) {
  DivergenceSpec spec;
  spec.critical = std::string("c");  // move-assign: GCC 12 -Wrestrict false positive (PR 105329) on = "c"
  spec.branches.push_back({s, "k", exponent, std::nullopt});
  const auto f = fit_divergence(spec, {});
  Law l;
  l.crit = f.solution.value[0];
  l.c = f.solution.value[1];
  l.crit_err = f.solution.err[0];
  l.c_err = f.solution.err[1];
  l.exponent = exponent;
  l.chi2 = f.solution.chi2;
  l.dof = f.solution.dof;
  return l;
}

// Where ln(−1 law) = ln(OH law) in [a, b]; the closest approach when they do not cross.
double crossing(const Law& lo, const Law& hi, double a, double b) {
  constexpr int steps = 200;
  auto diff = [&](double phi) {
    const double u = lo(phi), v = hi(phi);
    return (u > 0 && v > 0 && phi < lo.crit) ? std::log(u) - std::log(v)
                                             : std::numeric_limits<double>::quiet_NaN();
  };
  double best = a, best_abs = std::numeric_limits<double>::infinity();
  double prev_x = a, prev = diff(a);
  for (int i = 0; i <= steps; ++i) {
    const double x = a + (b - a) * i / steps;
    const double d = diff(x);
    if (std::isfinite(d) && std::isfinite(prev) && i > 0 && (d == 0 || (d > 0) != (prev > 0)))
      return prev_x + (x - prev_x) * prev / (prev - d);  // linear interpolation of the root
    if (std::isfinite(d) && std::abs(d) < best_abs) best_abs = std::abs(d), best = x;
    prev = d, prev_x = x;
  }
  return best;
}

// The split with the smallest total χ²; throws FitError when no split can be fitted.
Split best_split(const Series& s, double oh_exponent) {
  std::vector<double> u = s.x;
  u.erase(std::unique(u.begin(), u.end()), u.end());
  Split best;
  double best_chi2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < u.size(); ++k) {
    const Series low = restrict(s, u.front(), u[k - 1]);
    const Series high = restrict(s, u[k], u.back());
    if (low.size() < min_part || high.size() < min_part) continue;
    try {
      Split sp;
      sp.minus1 = fit_law_part(low, 1.0);
      sp.oh = fit_law_part(high, oh_exponent);
      const double c2 = sp.minus1.chi2 + sp.oh.chi2;
      if (c2 < best_chi2) {
        best_chi2 = c2;
        sp.last_minus1 = u[k - 1], sp.first_oh = u[k];
        sp.n_minus1 = low.size(), sp.n_oh = high.size();
        best = sp;
      }
    } catch (const FitInputError&) {
      throw;
    } catch (const FitError&) {
    }
  }
  if (!std::isfinite(best_chi2))
    throw FitError(fmt::format("crossover: no split of the {} points into a -1 part and an OH "
                               "part (at least {} points each) could be fitted", s.size(), min_part));
  // The crossing is searched one gap width either side of the gap too: with a continuous
  // kink the two fitted laws meet near the gap's edge, and noise must be able to move the
  // estimate across it rather than pile it up on a grid point.
  const double gap = best.first_oh - best.last_minus1;
  best.phi_cross = crossing(best.minus1, best.oh, best.last_minus1 - gap, best.first_oh + gap);
  return best;
}

// ln τ_ω* interpolated linearly in φ (extrapolated from the end segments).
double interpolate_log(const std::vector<double>& x, const std::vector<double>& y, double at) {
  std::size_t i = 1;
  while (i + 1 < x.size() && x[i] < at) ++i;
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return std::exp(std::log(y[i - 1]) + t * (std::log(y[i]) - std::log(y[i - 1])));
}

struct TauOmega {
  std::vector<double> phi, value, err;
};

// τ_ω* of the group, averaged over rows at the same φ, positive values only.
std::optional<TauOmega> tau_omega_of(const Table& group, const std::string& x) {
  if (!group.has("tau_omega_star")) return std::nullopt;
  const Series s = read_series(group, x, "tau_omega_star", "");
  TauOmega t;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.y[i] > 0)) continue;
    if (!t.phi.empty() && same_value(t.phi.back(), s.x[i])) continue;  // first replica only
    t.phi.push_back(s.x[i]);
    t.value.push_back(s.y[i]);
    t.err.push_back(s.errors_given ? s.err[i] : 0.0);
  }
  if (t.phi.size() < 2) return std::nullopt;
  return t;
}

nlohmann::json law_json(const Law& l, const char* crit, const char* pref, std::size_t n) {
  return {{crit, value_err(l.crit, l.crit_err)}, {pref, value_err(l.c, l.c_err)},
          {"exponent", l.exponent}, {"chi2_dof", l.chi2 / l.dof}, {"n_points", n}};
}

struct RngDeleter {
  void operator()(gsl_rng* r) const { gsl_rng_free(r); }
};

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

nlohmann::json crossover_of(const Table& group, const FitRequest& r, const std::string& y,
                            double oh_exponent, double& chi2_sum, int& dof_sum, std::size_t& n_sum,
                            double& lo, double& hi) {
  const Series s = read_series(group, r.x, y, r.err, r.window);
  if (s.size() < 2 * min_part)
    throw FitError(fmt::format("crossover: too few points ({}; need at least {})", s.size(), 2 * min_part));
  const Split best = best_split(s, oh_exponent);
  const auto tau = tau_omega_of(group, r.x);

  // Parametric bootstrap over the data's error bars (the scatter of the best fit when the
  // table has no error column).
  double sigma_scale = 1.0;
  if (!s.errors_given)
    sigma_scale = std::sqrt((best.minus1.chi2 + best.oh.chi2) / (best.minus1.dof + best.oh.dof));
  std::unique_ptr<gsl_rng, RngDeleter> rng(gsl_rng_alloc(gsl_rng_mt19937));
  gsl_rng_set(rng.get(), 20100101);
  std::vector<double> phis, taus;
  int failed = 0;
  for (int b = 0; b < crossover_bootstrap_replicas; ++b) {
    Series rep = s;
    for (std::size_t i = 0; i < rep.size(); ++i)
      rep.y[i] += gsl_ran_gaussian(rng.get(), s.err[i] * sigma_scale);
    std::vector<double> tv;
    if (tau)
      for (std::size_t i = 0; i < tau->phi.size(); ++i)
        tv.push_back(std::max(tau->value[i] + gsl_ran_gaussian(rng.get(), tau->err[i]), 1e-300));
    try {
      const double pc = best_split(rep, oh_exponent).phi_cross;
      phis.push_back(pc);
      if (tau) taus.push_back(interpolate_log(tau->phi, tv, pc));
    } catch (const FitError&) {
      ++failed;
    }
  }
  if (phis.size() < crossover_bootstrap_replicas / 2)
    throw FitError(fmt::format("crossover: the bootstrap failed in {} of {} replicas", failed,
                               crossover_bootstrap_replicas));

  nlohmann::json out;
  out["phi_cross"] = value_err(best.phi_cross, stddev(phis));
  if (tau)
    out["tau_omega_star_at_cross"] =
        value_err(interpolate_log(tau->phi, tau->value, best.phi_cross), stddev(taus));
  out["split"] = {{"last_minus1", best.last_minus1}, {"first_OH", best.first_oh}};
  out["minus1"] = law_json(best.minus1, "phi_max", "A", best.n_minus1);
  out["OH"] = law_json(best.oh, "phi_J", "a", best.n_oh);
  const double c2 = best.minus1.chi2 + best.oh.chi2;
  const int dof = best.minus1.dof + best.oh.dof;
  out["chi2_dof"] = c2 / dof;
  out["n_points"] = s.size();
  out["bootstrap"] = {{"replicas", crossover_bootstrap_replicas}, {"failed", failed}};
  chi2_sum += c2, dof_sum += dof, n_sum += s.size();
  lo = std::min(lo, s.x.front()), hi = std::max(hi, s.x.back());
  return out;
}

}  // namespace

nlohmann::json fit_crossover(const Table& table, const FitRequest& request) {
  const std::string y = request.y.empty() ? "P_star" : request.y;
  if (!request.fixed.empty())
    throw FitInputError(fmt::format("--fix {}: crossover has no parameter to fix",
                                    request.fixed.begin()->first));
  // OH exponent −2 for P*, −3 for η* (eqs. scaling:P, scaling:eta).
  const double oh_exponent = y == "eta_star" ? 3.0 : 2.0;
  std::vector<std::pair<std::optional<double>, Table>> groups;
  if (table.has("e")) {
    std::set<double> es;
    for (double e : table.numbers("e")) es.insert(e);
    for (double e : es) groups.emplace_back(e, table.where("e", fmt::format("{}", e)));
  } else {
    groups.emplace_back(std::nullopt, table);
  }
  nlohmann::json list = nlohmann::json::array();
  double chi2 = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int dof = 0;
  std::size_t n = 0;
  for (const auto& [e, g] : groups) {
    if (g.has(request.tau_col)) {
      std::set<double> taus;
      for (const auto& row : g.rows) {
        const std::size_t j = static_cast<std::size_t>(
            std::find(g.columns.begin(), g.columns.end(), request.tau_col) - g.columns.begin());
        if (auto v = parse_number(row[j])) taus.insert(*v);
      }
      if (taus.size() > 1)
        throw FitInputError(fmt::format("crossover: {}{} values of '{}' in one curve; select one "
                                        "with --where {}=...", e ? fmt::format("e = {} has ", *e) : "",
                                        taus.size(), request.tau_col, request.tau_col));
    }
    auto c = crossover_of(g, request, y, oh_exponent, chi2, dof, n, lo, hi);
    if (e) c["e"] = *e;
    list.push_back(c);
  }
  nlohmann::json out;
  out["model"] = "crossover";
  out["columns"] = {{"x", request.x}, {"y", y}};
  out["x"] = request.x;
  out["y"] = y;
  out["crossover"] = list;
  if (list.size() == 1) {
    out["phi_cross"] = list[0]["phi_cross"];
    if (list[0].contains("tau_omega_star_at_cross"))
      out["tau_omega_star_at_cross"] = list[0]["tau_omega_star_at_cross"];
  }
  out["chi2"] = chi2;
  out["dof"] = dof;
  out["chi2_dof"] = chi2 / dof;
  out["n_points"] = n;
  out["window"] = {lo, hi};
  out["window_selection"] = request.window ? "explicit" : "all points of each e";
  out["errors_scaled"] = {{"scaled", false},
                          {"reason", "phi_cross errors are bootstrap standard deviations over the "
                                     "data's error bars"}};
  return out;
}

std::string crossover_plot_csv(const Table&, const FitRequest& request, const nlohmann::json& r,
                               int samples) {
  std::string csv = fmt::format("e,{},minus1,OH\n", request.x);
  for (const auto& c : r.at("crossover")) {
    const std::string e = c.contains("e") ? fmt::format("{}", c["e"].get<double>()) : "";
    Law m1, oh;
    m1.crit = c["minus1"]["phi_max"]["value"].get<double>();
    m1.c = c["minus1"]["A"]["value"].get<double>();
    m1.exponent = 1;
    oh.crit = c["OH"]["phi_J"]["value"].get<double>();
    oh.c = c["OH"]["a"]["value"].get<double>();
    oh.exponent = c["OH"]["exponent"].get<double>();
    const double lo = r["window"][0].get<double>(), hi = r["window"][1].get<double>();
    const double m1_hi = c["split"]["first_OH"].get<double>();
    const double oh_lo = c["split"]["last_minus1"].get<double>();
    for (int i = 0; i < samples; ++i) {
      const double x = lo + (hi - lo) * i / std::max(samples - 1, 1);
      const std::string a = (x <= m1_hi && x < m1.crit) ? fmt::format("{}", m1(x)) : "";
      const std::string b = (x >= oh_lo && x < oh.crit) ? fmt::format("{}", oh(x)) : "";
      csv += fmt::format("{},{},{},{}\n", e, x, a, b);
    }
  }
  return csv;
}

}  // namespace jamflow::fits
