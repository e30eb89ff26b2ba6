// Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989): blocking transformation of a series;
// the optimal block of Wolff, Comput. Phys. Commun. 156, 143 (2004), eq. 47, and Lee et al.,
// Phys. Rev. E 83, 066706 (2011), eq. 14 (as in pyblock's find_optimal_block); Wolff's
// Γ-method (same paper, eqs. 31–52) for the τ_int the adaptive stop's span test uses.

#include "sim/block_average.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jamflow::sim {
namespace {

struct Level {
  double err;       ///< sqrt(Σ (b − mean)² / (m (m − 1))) over the m block means b
  long long blocks;
};

/// The blocking curve: level k has blocks of 2^k entries (a trailing odd entry is dropped).
std::vector<Level> blocking_curve(const std::vector<double>& values, double mean) {
  std::vector<Level> curve;
  std::vector<double> x = values;
  while (x.size() >= 2) {
    const std::size_t n = x.size();
    double c = 0;
    for (double v : x) c += (v - mean) * (v - mean);
    curve.push_back({std::sqrt(c / (static_cast<double>(n) * static_cast<double>(n - 1))), static_cast<long long>(n)});
    for (std::size_t k = 0; k < n / 2; ++k) x[k] = 0.5 * (x[2 * k] + x[2 * k + 1]);
    x.resize(n / 2);
  }
  return curve;
}

/// Relative standard deviation of a level's error estimate (m blocks, Gaussian block means).
double relative_uncertainty(long long blocks) { return 1.0 / std::sqrt(2.0 * static_cast<double>(blocks - 1)); }

/// A level's squared error corrected for the mean-subtraction bias. For blocks longer than the
/// correlation time, E[err_m²] ≈ V (1 − (m + 1) τ_int / n) (block means correlate with the
/// overall mean), and 2 τ_int = V / err_1² (err_1 the naive error of level 0). Solving the
/// quadratic a V² − V + err_m² = 0, a = (m + 1) / (2 n err_1²), on the branch that tends to
/// err_m² for short correlations; with no real root the vertex 1/(2a) is the bound.
double bias_corrected_variance(const Level& l, double naive_err, double n) {
  const double a = static_cast<double>(l.blocks + 1) / (2 * n * naive_err * naive_err);
  const double disc = 1 - 4 * a * l.err * l.err;
  const double v = disc > 0 ? (1 - std::sqrt(disc)) / (2 * a) : 1 / (2 * a);
  return std::max(v, l.err * l.err);  // beyond the vertex the model says nothing: never below the raw
}

}  // namespace

void Series::add(double v) {
  pending += v;
  if (++pending_n < per_entry) return;
  values.push_back(pending / static_cast<double>(per_entry));
  pending = 0;
  pending_n = 0;
  if (values.size() < capacity) return;
  for (std::size_t k = 0; k < values.size() / 2; ++k) values[k] = 0.5 * (values[2 * k] + values[2 * k + 1]);
  values.resize(values.size() / 2);
  per_entry *= 2;
}

double series_mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

MeanError blocking_error(const std::vector<double>& values) {
  MeanError r;
  const std::size_t n0 = values.size();
  if (n0 == 0) {
    r.mean = r.err = std::numeric_limits<double>::quiet_NaN();
    r.converged = false;
    return r;
  }
  r.mean = series_mean(values);
  if (n0 < 2) {
    r.err = std::numeric_limits<double>::quiet_NaN();
    r.converged = false;
    return r;
  }
  const std::vector<Level> curve = blocking_curve(values, r.mean);
  const double naive = curve[0].err, n = static_cast<double>(n0);
  if (naive == 0) return r;  // a constant series: the mean is exact
  const int levels = static_cast<int>(curve.size());

  // Optimal level (Lee et al.): B³ > 2 n (err_B / err_1)⁴, where (err_B / err_1)² estimates
  // 2 τ_int; it balances the bias ~τ/B of short blocks against the noise ~sqrt(B/n) of few.
  int opt = -1;
  for (int k = 0; k < levels && curve[k].blocks >= plateau_min_blocks; ++k) {
    const double ratio = curve[k].err / naive;
    if (std::pow(2.0, 3.0 * k) > 2 * n * ratio * ratio * ratio * ratio) {
      opt = k;
      break;
    }
  }
  // The plateau test (Flyvbjerg–Petersen): later levels must agree within their own noise.
  bool plateau = opt >= 0;
  for (int k = opt + 1; plateau && k < levels && curve[k].blocks >= plateau_check_blocks; ++k)
    if (curve[k].err > curve[opt].err * (1 + 3 * relative_uncertainty(curve[k].blocks))) plateau = false;
  if (plateau) {
    r.level = opt;
    r.err = curve[opt].err;
    for (int k = opt + 1; k < levels && curve[k].blocks >= plateau_err_blocks; ++k)
      if (curve[k].err > r.err) r.err = curve[k].err, r.level = k;
    return r;
  }
  // Not converged: the correlation time is not small against the series. A conservative error
  // from the long blocks, each corrected for the mean-subtraction bias, the largest taken.
  r.converged = false;
  r.err = naive;
  r.level = 0;
  for (int k = 0; k < levels && curve[k].blocks >= fallback_min_blocks; ++k) {
    const double e = std::sqrt(bias_corrected_variance(curve[k], naive, n));
    if (e > r.err) r.err = e, r.level = k;
  }
  r.inflation = r.err / curve[r.level].err;
  return r;
}

MeanError blocked_jackknife(const std::vector<const std::vector<double>*>& series, int level,
                            const std::function<double(const std::vector<double>&)>& f) {
  MeanError r;
  r.level = level;
  const std::size_t m = series.size();
  const std::size_t n = series.empty() ? 0 : series[0]->size();
  std::vector<double> means(m, 0.0);
  for (std::size_t a = 0; a < m; ++a) {
    for (double v : *series[a]) means[a] += v;
    means[a] /= static_cast<double>(std::max<std::size_t>(n, 1));
  }
  r.mean = n == 0 ? std::numeric_limits<double>::quiet_NaN() : f(means);
  const std::size_t B = std::size_t{1} << level;
  const std::size_t nb = n / B;
  if (nb < 2) {
    r.err = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // Totals over the blocks used, then delete-one-block means.
  std::vector<double> total(m, 0.0);
  std::vector<std::vector<double>> block(m, std::vector<double>(nb, 0.0));
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < nb; ++b) {
      double s = 0;
      for (std::size_t k = b * B; k < (b + 1) * B; ++k) s += (*series[a])[k];
      block[a][b] = s;
      total[a] += s;
    }
  std::vector<double> est(nb), loo(m);
  double mean_est = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t a = 0; a < m; ++a) loo[a] = (total[a] - block[a][b]) / static_cast<double>((nb - 1) * B);
    est[b] = f(loo);
    mean_est += est[b];
  }
  mean_est /= static_cast<double>(nb);
  double var = 0;
  for (double v : est) var += (v - mean_est) * (v - mean_est);
  r.err = std::sqrt(var * static_cast<double>(nb - 1) / static_cast<double>(nb));
  return r;
}

std::vector<double> linearised(const std::vector<const std::vector<double>*>& series,
                               const std::function<double(const std::vector<double>&)>& f) {
  const std::size_t m = series.size(), n = series.empty() ? 0 : series[0]->size();
  std::vector<double> means(m, 0.0);
  for (std::size_t a = 0; a < m; ++a) {
    for (double v : *series[a]) means[a] += v;
    means[a] /= static_cast<double>(std::max<std::size_t>(n, 1));
  }
  // Gradient of f at the means by central differences (relative step: the series' scales
  // differ by orders of magnitude, T ~ 1e-6 against P ~ 1e-5).
  std::vector<double> grad(m), arg = means;
  for (std::size_t a = 0; a < m; ++a) {
    const double h = 1e-6 * (means[a] != 0 ? std::abs(means[a]) : 1.0);
    arg[a] = means[a] + h;
    const double up = f(arg);
    arg[a] = means[a] - h;
    grad[a] = (up - f(arg)) / (2 * h);
    arg[a] = means[a];
  }
  std::vector<double> z(n, 0.0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t t = 0; t < n; ++t) z[t] += grad[a] * ((*series[a])[t] - means[a]);
  return z;
}

MeanError ratio_error(const std::vector<const std::vector<double>*>& series,
                      const std::function<double(const std::vector<double>&)>& f) {
  const std::size_t n = series.empty() ? 0 : series[0]->size();
  if (n < 2) return blocked_jackknife(series, 0, f);
  const MeanError lin = blocking_error(linearised(series, f));
  MeanError r = blocked_jackknife(series, lin.level, f);
  r.err *= lin.inflation;
  r.converged = lin.converged;
  r.inflation = lin.inflation;
  return r;
}

double gamma_tau_int(const std::vector<double>& values, std::size_t n) {
  n = std::min(n, values.size());
  if (n < 2) return std::numeric_limits<double>::infinity();
  // Pool into m blocks of b entries, the oldest n − m b entries left out.
  const std::size_t b = (n + gamma_max_blocks - 1) / gamma_max_blocks, m = n / b, first = n - m * b;
  double mean = 0, raw = 0;
  for (std::size_t t = first; t < n; ++t) mean += values[t];
  mean /= static_cast<double>(m * b);
  for (std::size_t t = first; t < n; ++t) raw += (values[t] - mean) * (values[t] - mean);
  raw /= static_cast<double>(m * b);  // Γ(0) of the entries: the naive error² is raw / (m b)
  if (raw == 0) return 0.5;           // a constant series
  std::vector<double> y(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < b; ++k) y[i] += values[first + i * b + k];
    y[i] = y[i] / static_cast<double>(b) - mean;
  }
  const auto gamma = [&](std::size_t t) {
    double c = 0;
    for (std::size_t i = 0; i + t < m; ++i) c += y[i] * y[i + t];
    return c / static_cast<double>(m - t);
  };
  const double g0 = gamma(0), md = static_cast<double>(m);
  if (g0 == 0) return 0.5;
  // Wolff's automatic window (eq. 52): τ(W) = S / ln((2τ_int(W) + 1)/(2τ_int(W) − 1)) is the
  // exponential time an exponential decay with this τ_int(W) would have.
  constexpr double S = 1.5;
  double C = g0;
  for (std::size_t W = 1; W <= m / 2; ++W) {
    C += 2 * gamma(W);
    const double ti = C / (2 * g0);
    const double tw = ti <= 0.5 ? std::numeric_limits<double>::min() : S / std::log((2 * ti + 1) / (2 * ti - 1));
    if (std::exp(-static_cast<double>(W) / tw) - tw / std::sqrt(static_cast<double>(W) * md) < 0) {
      const double err2 = std::max(C, 0.0) * (1 + (2.0 * static_cast<double>(W) + 1) / md) / md;  // eq. 49
      return 0.5 * err2 / (raw / static_cast<double>(m * b));
    }
  }
  return std::numeric_limits<double>::infinity();
}

bool spans_enough(double tau_int, std::size_t n) {
  const double len = static_cast<double>(n);
  return len >= stop_min_entries && std::isfinite(tau_int) && len >= stop_min_span * tau_int;
}

bool resolved(std::size_t n, const std::function<double(std::size_t)>& tau) {
  double half = 0;
  for (std::size_t q = 4; q <= 8; ++q) {
    const std::size_t k = n * q / 8;
    const double t = tau(k);
    if (!spans_enough(t, k)) return false;
    if (q == 4) half = t;
    if (q == 8 && !(t <= stop_max_tau_growth * half)) return false;
  }
  return true;
}

double projected_relative_error(std::size_t n, const std::function<double(std::size_t)>& rel_err) {
  double sum = 0;
  for (std::size_t q = 4; q <= 8; ++q) {
    const std::size_t k = n * q / 8;
    const double r = rel_err(k);
    if (!std::isfinite(r)) return std::numeric_limits<double>::infinity();
    sum += r * std::sqrt(static_cast<double>(k) / static_cast<double>(n));  // err ∝ 1/√k
  }
  return sum / 5;
}

}  // namespace jamflow::sim
