// The adaptive stop's rule (projected_relative_error over errors to stop on, block_average.hpp)
// on AR(1) series of known τ_int, run as the engine runs it: the series grows by a chunk, the
// rule looks after each chunk, and the run ends at the first look at or below the target. The
// stationary mean is 1 and σ is chosen so that the exact error reaches the target at n_need
// entries: the stop must come near n_need, and the reported error must cover the true one.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ar1.hpp"
#include "sim/block_average.hpp"

using namespace jamflow::sim;
using namespace jamflow::sim::testing;

namespace {

constexpr double target = 0.01;

struct Stops {
  int runs = 0, capped = 0, covered = 0;
  double length = 0;      ///< mean stop length / n_need
  double chi2 = 0;        ///< mean of (mean − 1)² / err²
  double true_sq = 0;     ///< mean of (mean − 1)²
};

double relative_error_to_stop_on(const std::vector<double>& x, std::size_t k) {
  const MeanError m = blocking_error(std::vector<double>(x.begin(), x.begin() + static_cast<long>(k)));
  return error_to_stop_on(m, k) ? std::abs(m.err / m.mean) : INFINITY;
}

/// `reps` adaptive runs on AR(1) of τ_int `tau` (entries), looking every `chunk` entries.
Stops adaptive(double tau, double need_over_tau, int chunk, int reps, unsigned long seed) {
  Ar1 gen(seed);
  const double a = a_for_tau(tau), n_need = need_over_tau * tau;
  // exact error ≈ σ_x √(2 τ / n): σ_x so that it equals the target at n_need.
  const double scale = target * std::sqrt(n_need / (2 * tau)) * std::sqrt(1 - a * a);
  const auto cap = static_cast<std::size_t>(20 * n_need);
  Stops s;
  for (int r = 0; r < reps; ++r) {
    gen.start(a);
    std::vector<double> x;
    bool stopped = false;
    while (!stopped && x.size() < cap) {
      for (int k = 0; k < chunk; ++k) x.push_back(1 + scale * gen.next());
      stopped = projected_relative_error(x.size(), [&](std::size_t k) { return relative_error_to_stop_on(x, k); }) <= target;
    }
    const MeanError m = blocking_error(x);
    const double d = m.mean - 1;
    ++s.runs;
    s.capped += !stopped;
    s.covered += std::abs(d) < m.err;
    s.length += x.size() / n_need / reps;
    s.chi2 += d * d / (m.err * m.err) / reps;
    s.true_sq += d * d / reps;
  }
  return s;
}

}  // namespace

// τ_int = 20 and 100 entries, target reached at 50 τ_int (the regime of bidisperse P*, η* at 1 %)
// and τ_int = 20 at 200 τ_int, looking every τ_int / 2 (the engine looks every 0.5 strain).
// Measured over 200 runs (seed 21; seed 5 alike): stop length / n_need 1.97, 1.87, 1.38; χ²
// 0.90, 1.14, 0.96; one-σ coverage 0.76, 0.69, 0.76; rms true error / target 0.77, 0.83, 0.96.
// With one look's error alone (no prefixes, span ≥ 20) χ² was 1.6–1.7 and the true error up to
// 1.22× the target. Length above 1: the span ≥ 32 τ_int of every prefix (so ≥ 64 τ_int) and the
// conservative error. Bounds: the rms error within 1.25× the target, χ² ≤ 2 (its mean over 200
// heavy-tailed ratios scatters by ~0.2), coverage ≥ 0.58 (3 binomial σ below 0.683), length
// 1.0–2.5.
TEST(AdaptiveStop, StopsNearTheNeededLengthAndItsErrorCoversTheTruth) {
  struct Case { double tau, need; };
  for (const Case c : {Case{20, 50}, Case{100, 50}, Case{20, 200}}) {
    const Stops s = adaptive(c.tau, c.need, static_cast<int>(c.tau / 2), 200, 21);
    EXPECT_EQ(s.capped, 0) << c.tau << ' ' << c.need;
    EXPECT_GE(s.length, 1.0) << c.tau << ' ' << c.need;
    EXPECT_LE(s.length, 2.5) << c.tau << ' ' << c.need;
    EXPECT_LE(std::sqrt(s.true_sq) / target, 1.25) << c.tau << ' ' << c.need;
    EXPECT_LE(s.chi2, 2.0) << c.tau << ' ' << c.need;
    EXPECT_GE(static_cast<double>(s.covered) / s.runs, 0.58) << c.tau << ' ' << c.need;
  }
}

// A series of a few τ_int has a tiny naive error; its conservative error implies τ_int ≳ n / 8
// or so, and it must not span 32 of them at every prefix, however small the error is: τ_int =
// 4000, n ≤ 8000 (2 τ_int), 100 realisations (0 of 400 measured at 2, 4 and 8 τ_int; with a
// span of 20, 9, 7 of 400 passed).
TEST(AdaptiveStop, NeverStopsOnASeriesOfAFewCorrelationTimes) {
  Ar1 gen(22);
  const double a = a_for_tau(4000);
  int stopped = 0;
  for (int r = 0; r < 100; ++r) {
    const std::vector<double> x = [&] {
      std::vector<double> v = gen.series(a, 8000);
      for (double& y : v) y = 1 + 1e-6 * y;  // errors far below any target
      return v;
    }();
    for (std::size_t n = 512; n <= x.size(); n += 512)
      if (std::isfinite(projected_relative_error(n, [&](std::size_t k) { return relative_error_to_stop_on(x, k); }))) {
        ++stopped;
        break;
      }
  }
  EXPECT_EQ(stopped, 0);
}

// The rule's parts: fewer than 256 entries, a non-finite error, or a short span are not errors
// to stop on; a converged error is. The projection of an error that falls as 1/√k is the error.
TEST(AdaptiveStop, RuleParts) {
  MeanError m;
  m.err = 0.1, m.converged = false, m.tau_int = 10;
  EXPECT_FALSE(error_to_stop_on(m, 255));
  EXPECT_FALSE(error_to_stop_on(m, 319));  // < 32 τ_int
  EXPECT_TRUE(error_to_stop_on(m, 320));
  m.tau_int = 13;
  EXPECT_FALSE(error_to_stop_on(m, 415));  // 415 < 32 · 13
  EXPECT_TRUE(error_to_stop_on(m, 416));
  m.converged = true, m.tau_int = 1e9;
  EXPECT_TRUE(error_to_stop_on(m, 256));
  m.err = NAN;
  EXPECT_FALSE(error_to_stop_on(m, 1 << 20));
  EXPECT_NEAR(projected_relative_error(8000, [](std::size_t k) { return 0.02 * std::sqrt(8000.0 / k); }), 0.02, 1e-12);
  EXPECT_TRUE(std::isinf(projected_relative_error(8000, [](std::size_t k) { return k < 5000 ? INFINITY : 0.01; })));
}
