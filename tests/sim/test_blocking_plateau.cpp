// The blocking error's plateau test against AR(1) series of known integrated autocorrelation
// time: x_t = a x_{t−1} + ε_t, τ_int = (1 + a) / (2 (1 − a)), and the exact error of the mean
// of n stationary samples, σ² (n + 2 Σ_t (n − t) a^t) / n², σ² = 1/(1 − a²) (for n ≫ τ_int
// this is σ sqrt((1 + a)/((1 − a) n))).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/block_average.hpp"
#include "ar1.hpp"

using namespace jamflow::sim;
using namespace jamflow::sim::testing;

namespace {

struct Ratios {
  std::vector<double> r;
  int converged = 0;
  double mean() const { double s = 0; for (double v : r) s += v; return s / r.size(); }
  double sd() const {
    const double m = mean();
    double s = 0;
    for (double v : r) s += (v - m) * (v - m);
    return std::sqrt(s / (r.size() - 1));
  }
  double quantile(double q) const {
    std::vector<double> v = r;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * (v.size() - 1))];
  }
};

Ratios ratios(double tau_int, int n, int reps, unsigned long seed) {
  Ar1 gen(seed);
  const double a = a_for_tau(tau_int), exact = exact_error(a, n);
  Ratios out;
  for (int k = 0; k < reps; ++k) {
    const MeanError m = blocking_error(gen.series(a, n));
    out.r.push_back(m.err / exact);
    out.converged += m.converged;
  }
  return out;
}

}  // namespace

// Short (τ_int = 1.5) and long (τ_int = 50) correlations in series of 2^16 ≫ 500 τ_int: the
// curve reaches its plateau, and the mean ratio to the exact error is 1 within 4 standard
// errors of the mean over the realisations, plus 6 % for the known upward bias of taking the
// largest plateau level (mean ratio measured 1.061, 1.004, 0.986 at τ_int = 1.5, 9.5, 50 and
// n/τ_int ≥ 1300, 400 realisations each).
TEST(BlockingPlateau, ConvergedErrorMatchesTheExactAr1Error) {
  for (const double tau : {1.5, 50.0}) {
    const int reps = 32;
    const Ratios r = ratios(tau, 1 << 16, reps, 11);
    // False alarms of the plateau test: 1 % measured (4 of 400); > 4 of 32 is > 4σ of 3 %.
    EXPECT_GE(r.converged, reps - 4) << tau;
    EXPECT_NEAR(r.mean(), 1.0, 4 * r.sd() / std::sqrt(reps) + 0.06) << tau;
    EXPECT_GT(r.quantile(0.0), 0.6) << tau;  // every single one: m ≥ 16 blocks, 1/sqrt(2·15) = 18 %
  }
}

// A series only 8 τ_int long (n = 4096, τ_int = 512): the blocks that keep 32 of them are 1/4
// of τ_int, the old rule gave ~0.3 of the error. Now the flag says unconverged, and the
// conservative error is not below 1/3 of the truth in more than 10 % of realisations (measured
// 2.75 % of 400; 10 % of 200 is 6σ of the binomial above it), with a median ≥ 0.6 (measured
// 0.74; at n = 4 τ_int it is 0.53 and 12 % are below 1/3: the flag is the real answer there).
TEST(BlockingPlateau, ShortSeriesIsFlaggedAndNotFarTooSmall) {
  const int reps = 200;
  const Ratios r = ratios(512, 4096, reps, 12);
  EXPECT_EQ(r.converged, 0);
  int far_too_small = 0;
  for (double v : r.r) far_too_small += v < 1.0 / 3;
  EXPECT_LE(far_too_small, reps * 10 / 100);
  EXPECT_GE(r.quantile(0.5), 0.6);
  EXPECT_LE(r.quantile(0.5), 1.5);  // conservative, not absurd
}

// Between the two (n/τ_int = 32 … 128) the flag is off and the error is conservative: median
// ratio ≥ 0.9 (measured 1.11 … 1.14, 10 % quantile 0.76 … 0.92).
TEST(BlockingPlateau, IntermediateSeriesIsFlaggedAndConservative) {
  for (const double tau : {32.0, 128.0}) {
    const Ratios r = ratios(tau, 4096, 100, 13);
    EXPECT_LE(r.converged, 5) << tau;
    EXPECT_GE(r.quantile(0.5), 0.9) << tau;
  }
}

// Coverage: over 400 independent realisations (τ_int = 9.5, n = 2^14) the true mean 0 lies
// within ±err of the sample mean in 68.3 % ± 3 binomial σ (sqrt(0.683 · 0.317 / 400) = 2.3 %).
TEST(BlockingPlateau, OneSigmaCoverageOfIndependentRealisations) {
  Ar1 gen(14);
  const double a = a_for_tau(9.5);
  const int reps = 400;
  int inside = 0;
  for (int k = 0; k < reps; ++k) {
    const MeanError m = blocking_error(gen.series(a, 1 << 14));
    inside += std::abs(m.mean) < m.err;
  }
  const double p = 0.6827, tol = 3 * std::sqrt(p * (1 - p) / reps);
  EXPECT_NEAR(static_cast<double>(inside) / reps, p, tol);
}

// A ratio of slowly correlated series inherits the flag, and its error is inflated with it;
// a ratio of well-sampled series matches the plain blocked jackknife at its level.
TEST(BlockingPlateau, RatioErrorCarriesTheFlag) {
  Ar1 gen(15);
  auto shifted = [](std::vector<double> x, double c) {
    for (double& v : x) v += c;
    return x;
  };
  const auto f = [](const std::vector<double>& m) { return m[0] / m[1]; };
  const auto num = shifted(gen.series(a_for_tau(3), 1 << 16), 10), den = shifted(gen.series(a_for_tau(3), 1 << 16), 5);
  const MeanError good = ratio_error({&num, &den}, f);
  EXPECT_TRUE(good.converged);
  EXPECT_DOUBLE_EQ(good.inflation, 1.0);
  EXPECT_DOUBLE_EQ(good.err, blocked_jackknife({&num, &den}, good.level, f).err);
  const auto slow = shifted(gen.series(a_for_tau(512), 4096), 10), den2 = shifted(gen.series(a_for_tau(3), 4096), 5);
  const MeanError bad = ratio_error({&slow, &den2}, f);
  EXPECT_FALSE(bad.converged);
  EXPECT_GE(bad.inflation, 1.0);
  // The delta method: d(N/D) ≈ dN / D for an independent, much better-known denominator.
  const MeanError num_err = blocking_error(slow);
  EXPECT_NEAR(bad.err / (num_err.err / 5), 1.0, 0.3);
}
