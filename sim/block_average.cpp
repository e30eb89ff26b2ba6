// Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989): blocking transformation of a series.

#include "sim/block_average.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jamflow::sim {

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

MeanError blocking_error(const std::vector<double>& values) {
  MeanError r;
  const std::size_t n0 = values.size();
  if (n0 == 0) {
    r.mean = r.err = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double sum = 0;
  for (double v : values) sum += v;
  r.mean = sum / static_cast<double>(n0);
  if (n0 < 2) {
    r.err = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  std::vector<double> x = values;
  double best = -1;
  int level = 0;
  for (int lv = 0; x.size() >= 2; ++lv) {
    const std::size_t n = x.size();
    double c0 = 0;
    for (double v : x) c0 += (v - r.mean) * (v - r.mean);
    c0 /= static_cast<double>(n);
    const double err = std::sqrt(c0 / static_cast<double>(n - 1));
    if (lv == 0 || (n >= 32 && err > best)) {
      best = err;
      level = lv;
    }
    if (n < 64) break;  // the next level would have fewer than 32 blocks
    for (std::size_t k = 0; k < n / 2; ++k) x[k] = 0.5 * (x[2 * k] + x[2 * k + 1]);
    x.resize(n / 2);
  }
  r.err = best;
  r.level = level;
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

}  // namespace jamflow::sim
