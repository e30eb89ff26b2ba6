// Divergence-law fits: parameter layout, analytic Jacobian, automatic starting values.
#include "fits/power_law_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace jamflow::fits {
namespace {

struct Layout {
  std::vector<std::string> names;
  std::vector<int> pref_index;  // per branch: index of its prefactor, −1 when tied
  int x_index = -1;
};

Layout layout_of(const DivergenceSpec& spec) {
  Layout l;
  l.names.push_back(spec.critical);
  for (const auto& b : spec.branches) {
    if (b.tie) {
      l.pref_index.push_back(-1);
    } else {
      l.pref_index.push_back(static_cast<int>(l.names.size()));
      l.names.push_back(b.prefactor);
    }
  }
  if (spec.free_exponent) {
    l.x_index = static_cast<int>(l.names.size());
    l.names.push_back("x");
  }
  return l;
}

double branch_exponent(const Branch& b, const Layout& l, const std::vector<double>& p) {
  return l.x_index >= 0 ? p[l.x_index] : b.exponent;
}

// χ² of the start candidate p (prefactors and x filled in by the caller).
double chi2_at(const DivergenceSpec& spec, const Layout& l, const std::vector<double>& p) {
  double chi2 = 0;
  for (std::size_t k = 0; k < spec.branches.size(); ++k) {
    const auto& b = spec.branches[k];
    const double c = b.tie ? *b.tie * p[0] : p[l.pref_index[k]];
    const double x = branch_exponent(b, l, p);
    for (std::size_t i = 0; i < b.data.size(); ++i) {
      const double r = (divergence(b.data.x[i], p[0], c, x) - b.data.y[i]) / b.data.err[i];
      chi2 += r * r;
    }
  }
  return std::isfinite(chi2) ? chi2 : std::numeric_limits<double>::infinity();
}

// At a trial φ_c: x from the weighted regression of ln y on ln(φ_c − φ) (free exponent
// only), then each free prefactor by linear least squares, c = Σ w y f / Σ w f².
void fill_linear(const DivergenceSpec& spec, const Layout& l, const std::vector<bool>& fixed,
                 std::vector<double>& p) {
  if (l.x_index >= 0 && !fixed[l.x_index]) {
    const auto& d = spec.branches[0].data;
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!(d.y[i] > 0)) continue;
      const double w = (d.y[i] / d.err[i]) * (d.y[i] / d.err[i]);
      const double u = std::log(p[0] - d.x[i]), v = std::log(d.y[i]);
      sw += w, sx += w * u, sy += w * v, sxx += w * u * u, sxy += w * u * v;
    }
    const double det = sw * sxx - sx * sx;
    p[l.x_index] = det > 0 ? -(sw * sxy - sx * sy) / det : 1.0;
  }
  for (std::size_t k = 0; k < spec.branches.size(); ++k) {
    const int j = l.pref_index[k];
    if (j < 0 || fixed[j]) continue;
    const auto& b = spec.branches[k];
    const double x = branch_exponent(b, l, p);
    double num = 0, den = 0;
    for (std::size_t i = 0; i < b.data.size(); ++i) {
      const double f = std::pow(p[0] - b.data.x[i], -x) / b.data.err[i];
      num += f * b.data.y[i] / b.data.err[i];
      den += f * f;
    }
    p[j] = den > 0 ? num / den : 1.0;
  }
}

}  // namespace

double divergence(double phi, double phi_c, double c, double x) {
  return c * std::pow(phi_c - phi, -x);
}

double DivergenceFit::value(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return solution.value[i];
  throw FitError("no parameter " + name);
}
double DivergenceFit::error(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return solution.err[i];
  throw FitError("no parameter " + name);
}

DivergenceFit fit_divergence(const DivergenceSpec& spec, const std::map<std::string, double>& fixed,
                             const SolveOptions& options) {
  const Layout l = layout_of(spec);
  const std::size_t np = l.names.size();
  double lo_x = std::numeric_limits<double>::infinity();
  double hi_x = -lo_x;
  std::size_t n = 0;
  for (const auto& b : spec.branches) {
    for (double x : b.data.x) lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    n += b.data.size();
  }
  if (n == 0) throw FitError("too few points: the window holds no data");

  Problem pr;
  pr.names = l.names;
  pr.start.assign(np, 0.0);
  pr.fixed.assign(np, false);
  pr.lower.assign(np, std::nullopt);
  pr.lower[0] = hi_x;  // φ_c above every density of the data
  for (const auto& [key, v] : fixed) {
    auto it = std::find(l.names.begin(), l.names.end(), key);
    if (it == l.names.end())
      throw FitInputError(fmt::format("--fix {}: not a free parameter of this model (parameters: {})",
                                      key, fmt::join(l.names, ", ")));
    const std::size_t i = static_cast<std::size_t>(it - l.names.begin());
    if (i == 0 && !(v > hi_x))
      throw FitInputError(fmt::format("--fix {}={}: must lie above the largest density of the "
                                      "data, {}", key, v, hi_x));
    pr.fixed[i] = true;
    pr.start[i] = v;
  }

  // Starting values: scan φ_c − max φ logarithmically from 1e-4 to 10 times the data's span.
  const double span = std::max(hi_x - lo_x, 1e-3);
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> p = pr.start, best_p = pr.start;
  const int steps = pr.fixed[0] ? 1 : 121;  // ~24 per decade
  for (int k = 0; k < steps; ++k) {
    if (!pr.fixed[0]) p[0] = hi_x + span * std::pow(10.0, -4.0 + 5.0 * k / (steps - 1));
    fill_linear(spec, l, pr.fixed, p);
    const double c2 = chi2_at(spec, l, p);
    if (c2 < best) best = c2, best_p = p;
  }
  pr.start = best_p;

  pr.n_residuals = n;
  pr.eval = [&spec, &l, np](const std::vector<double>& q, std::vector<double>& r,
                            std::vector<double>* J) {
    r.resize(0);
    if (J) J->assign(0, 0.0);
    for (std::size_t k = 0; k < spec.branches.size(); ++k) {
      const auto& b = spec.branches[k];
      const int j = l.pref_index[k];
      const double c = b.tie ? *b.tie * q[0] : q[j];
      const double x = branch_exponent(b, l, q);
      for (std::size_t i = 0; i < b.data.size(); ++i) {
        const double d = q[0] - b.data.x[i];
        const double f = std::pow(d, -x);  // (φ_c − φ)^(−x)
        const double s = b.data.err[i];
        r.push_back((c * f - b.data.y[i]) / s);
        if (!J) continue;
        std::vector<double> row(np, 0.0);
        row[0] = -x * c * f / d / s;            // ∂/∂φ_c of c d^(−x)
        if (b.tie) row[0] += *b.tie * f / s;     // c = tie·φ_c
        else row[j] = f / s;
        if (l.x_index >= 0) row[l.x_index] = -c * f * std::log(d) / s;
        J->insert(J->end(), row.begin(), row.end());
      }
    }
  };
  DivergenceFit out;
  out.names = l.names;
  out.solution = solve(pr, options);
  return out;
}

}  // namespace jamflow::fits
