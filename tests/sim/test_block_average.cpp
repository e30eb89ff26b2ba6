// Flyvbjerg–Petersen blocking and the blocked jackknife against the exact error of an AR(1)
// series (correlated samples must not be treated as independent).

#include <gtest/gtest.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>

#include "sim/block_average.hpp"

using namespace jamflow::sim;

namespace {

/// x_t = a x_{t−1} + ε_t, unit innovations: the error of the mean of n samples is
/// sqrt((1 + a)/(1 − a) / (1 − a²) / n) for n ≫ the correlation time.
std::vector<double> ar1(double a, int n, unsigned long seed, double mean = 0) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::vector<double> x(n);
  double v = 0;
  for (int t = 0; t < n; ++t) x[t] = mean + (v = a * v + gsl_ran_gaussian(rng, 1.0));
  gsl_rng_free(rng);
  return x;
}

}  // namespace

TEST(BlockAverage, CorrelatedErrorMatchesTheAr1Value) {
  const double a = 0.9;
  const int n = 1 << 17;
  const double exact = std::sqrt((1 + a) / (1 - a) / (1 - a * a) / n);
  // The blocked estimate scatters by ~sqrt(2/n_blocks) ≈ 15% at 32+ blocks; over 8 series the
  // mean ratio is within ±15% of 1 and every single one within ±45%.
  double ratio_sum = 0;
  for (int rep = 0; rep < 8; ++rep) {
    const MeanError m = blocking_error(ar1(a, n, 1 + rep));
    ratio_sum += m.err / exact;
    EXPECT_NEAR(m.err / exact, 1.0, 0.45) << rep;
    EXPECT_GT(m.level, 3);  // the correlation time (~19 samples) needs blocks of 16+
  }
  EXPECT_NEAR(ratio_sum / 8, 1.0, 0.15);
  // The naive error would be ~sqrt(19) ≈ 4.4 times too small.
  const auto x = ar1(a, n, 99);
  double var = 0, mean = 0;
  for (double v : x) mean += v / n;
  for (double v : x) var += (v - mean) * (v - mean) / (n - 1);
  EXPECT_LT(std::sqrt(var / n), 0.4 * blocking_error(x).err);
}

TEST(BlockAverage, JackknifeOfARatioMatchesErrorPropagation) {
  // Independent correlated numerator and denominator around 10 and 5: the error of the ratio
  // propagates as (N/D) sqrt((dN/N)² + (dD/D)²).
  const int n = 1 << 16;
  const auto num = ar1(0.8, n, 3, 10.0), den = ar1(0.8, n, 4, 5.0);
  const MeanError en = blocking_error(num), ed = blocking_error(den);
  const int level = std::max(en.level, ed.level);
  const MeanError r = blocked_jackknife({&num, &den}, level, [](const std::vector<double>& m) { return m[0] / m[1]; });
  const double expected = (en.mean / ed.mean) * std::hypot(en.err / en.mean, ed.err / ed.mean);
  EXPECT_NEAR(r.mean, en.mean / ed.mean, 1e-12);
  EXPECT_NEAR(r.err / expected, 1.0, 0.35);
}

TEST(BlockAverage, SeriesPoolingKeepsTheMean) {
  Series s;
  double sum = 0;
  const long long n = 3 * static_cast<long long>(Series::capacity) + 5;
  for (long long k = 0; k < n; ++k) {
    const double v = std::sin(0.001 * k);
    s.add(v);
    sum += v;
  }
  EXPECT_EQ(s.samples(), n);
  EXPECT_LE(s.values.size(), Series::capacity);
  EXPECT_EQ(s.per_entry, 4);
  double pooled = 0;
  for (double v : s.values) pooled += v * s.per_entry;
  EXPECT_NEAR(pooled + s.pending, sum, 1e-8);
}
