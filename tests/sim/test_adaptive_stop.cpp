// The adaptive stop's rule (projected_relative_error over prefixes to stop on, block_average.hpp,
// engine revision 5) on AR(1) series of known τ_int, run as the engine runs it: the series grows
// by a chunk, the rule looks after each chunk, and the run ends at the first look at or below the
// target. The stationary mean is 1 and σ is chosen so that the exact error reaches the target at
// n_need entries: the stop must come near n_need, and the reported error must cover the true one.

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
  double length_sq = 0;   ///< mean of (stop length / n_need)²
  double chi2 = 0;        ///< mean of (mean − 1)² / err²
  double true_sq = 0;     ///< mean of (mean − 1)²
  double sd_length() const { return std::sqrt(std::max(0.0, length_sq - length * length) / runs); }  ///< of the mean
};

/// What the engine's stop does at n entries (Sampler::worst_relative_error): the span tests on
/// the Γ-method τ_int of the prefixes, then the prefix-averaged blocking error.
double stop_error(const std::vector<double>& x, std::size_t n) {
  if (!resolved(n, [&](std::size_t k) { return gamma_tau_int(x, k); })) return INFINITY;
  return projected_relative_error(n, [&](std::size_t k) {
    const MeanError m = blocking_error(std::vector<double>(x.begin(), x.begin() + static_cast<long>(k)));
    return std::abs(m.err / m.mean);
  });
}

bool stops(const std::vector<double>& x, std::size_t n) { return stop_error(x, n) <= target; }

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
      stopped = stops(x, x.size());
    }
    const MeanError m = blocking_error(x);
    const double d = m.mean - 1, len = static_cast<double>(x.size()) / n_need;
    ++s.runs;
    s.capped += !stopped;
    s.covered += std::abs(d) < m.err;
    s.length += len / reps;
    s.length_sq += len * len / reps;
    s.chi2 += d * d / (m.err * m.err) / reps;
    s.true_sq += d * d / reps;
  }
  return s;
}

}  // namespace

// τ_int = 20 and 100 entries, target reached at 50 τ_int (the regime of bidisperse P*, η* at 1 %),
// τ_int = 20 at 200 τ_int, and τ_int = 100 at 13 τ_int (mono T at φ = 0.5, e = 0.99: 1 % at a
// strain of ~26–31 with τ_int ≈ 2), looking every τ_int / 2 (every τ_int / 4 in the last, as the
// engine at mono; every τ_int at 200 τ_int, as at bidisperse φ = 0.80). Measured (seed 21, 200
// runs; 100 at 200 τ_int): stop length / n_need 1.38 ± 0.05, 1.33 ± 0.05, 1.43 ± 0.06,
// 4.14 ± 0.14; revision 4's rule (span ≥ 32 blocking τ_int, no growth test) on the same series
// 1.97, 1.87, 1.38 (looking every τ_int / 2), 6.84. χ² 1.28, 1.31, 1.11, 1.37 (revision 4: 0.90,
// 1.14, 0.96, 1.33); rms true error / target 0.99, 1.05, 1.00, 0.56 (0.77, 0.83, 0.96, 0.46);
// one-σ coverage 0.64, 0.69, 0.76, 0.69. Bounds: the rms error within 1.25× the target; χ² ≤ 2.2
// (a mean of d²/err² with an estimated err is > 1 even for right bars, ν/(ν − 2) for ν effective
// degrees of freedom, and heavy-tailed: one early stop at 3 τ_int with a 4× small bar adds 0.1);
// coverage within 3 binomial σ of 0.683 from below; the length ≥ 1 and, where the span decides,
// below revision 4's by more than 4 standard errors of the mean length.
void check_stops(double tau, double need, int chunk, double revision4, int reps = 200) {
  const Stops s = adaptive(tau, need, chunk, reps, 21);
  std::printf("tau %.0f need %.0f: length %.2f ± %.2f, chi2 %.2f, rms/target %.2f, covered %d of %d\n", tau, need,
              s.length, s.sd_length(), s.chi2, std::sqrt(s.true_sq) / target, s.covered, s.runs);
  EXPECT_EQ(s.capped, 0);
  EXPECT_GE(s.length, 1.0);
  // At 200 τ_int the blocking error converges and the target, not the span, sets the stop:
  // both rules stop alike there. Elsewhere the new rule must stop materially earlier.
  if (need < 200) EXPECT_LT(s.length + 4 * s.sd_length(), revision4);
  else EXPECT_LE(s.length, 2.0);
  EXPECT_LE(std::sqrt(s.true_sq) / target, 1.25);
  EXPECT_LE(s.chi2, 2.2);
  EXPECT_GE(static_cast<double>(s.covered) / s.runs, 0.683 - 3 * std::sqrt(0.683 * 0.317 / reps));
}

TEST(AdaptiveStop, StopsNearTheNeededLengthAt50TauInt) {
  check_stops(20, 50, 10, 1.97);
  check_stops(100, 50, 50, 1.87);
}
TEST(AdaptiveStop, StopsNearTheNeededLengthAt200TauInt) { check_stops(20, 200, 20, 1.38, 100); }
TEST(AdaptiveStop, StopsNearTheNeededLengthAt13TauInt) { check_stops(100, 13, 25, 6.84); }

// A series of a few τ_int has a tiny naive error and can look flat by chance: with errors far
// below any target only the span and growth tests stand between it and a stop. τ_int = 4000,
// looks every 512 entries from 512 on, series of 2, 4 and 8 τ_int, 100 realisations each.
// Measured (200 realisations, seed 22): 0, 0 and 1 stopped (with a span of 25: 1, 4, 9; 20: 7,
// 12, 26). Bounds: none at 2 and 4 τ_int; at 8 τ_int at most 3 of 100 (a rate of 0.5 % gives
// ≤ 3 with probability 0.998).
TEST(AdaptiveStop, RarelyStopsOnASeriesOfAFewCorrelationTimes) {
  for (const double span : {2.0, 4.0, 8.0}) {
    Ar1 gen(22);
    const double a = a_for_tau(4000);
    int stopped = 0;
    for (int r = 0; r < 100; ++r) {
      std::vector<double> x = gen.series(a, static_cast<int>(span * 4000));
      for (double& y : x) y = 1 + 1e-6 * y;  // errors far below any target
      for (std::size_t n = 512; n <= x.size(); n += 512)
        if (std::isfinite(stop_error(x, n))) {
          ++stopped;
          break;
        }
    }
    std::printf("series of %.0f tau_int: %d of 100 stopped\n", span, stopped);
    if (span < 8) EXPECT_EQ(stopped, 0) << span;
    else EXPECT_LE(stopped, 3) << span;
  }
}

// Wolff's Γ-method τ_int on AR(1) of τ_int 10 and 200 over 100 τ_int and 4000 τ_int (where the
// pooling into 512 blocks makes blocks of 8–20 τ_int): its relative error is ≈ 2 √((W + ½ − τ)/m)
// (Wolff 2004, eq. 42), ≈ 0.3 at 100 τ_int (W ≈ 3 τ) and, with m = 512 blocks of W ≈ 2–3, ≈ 0.15
// at 4000 τ_int (measured over 100 series: sd 0.30, 0.15; means 1.00, 0.98 at τ_int 10, 1.05,
// 1.00 at 50). Mean over 20 series within 3.5 standard errors (0.25; 0.12).
TEST(AdaptiveStop, GammaMethodTauInt) {
  Ar1 gen(23);
  for (const double tau : {10.0, 200.0})
    for (const double length : {100.0, 4000.0}) {
      double sum = 0;
      for (int r = 0; r < 20; ++r) {
        const std::vector<double> x = gen.series(a_for_tau(tau), static_cast<int>(length * tau));
        sum += gamma_tau_int(x, x.size()) / tau / 20;
      }
      EXPECT_NEAR(sum, 1.0, length < 1000 ? 0.25 : 0.12) << tau << ' ' << length;
    }
  // A series of ~1 τ_int: the window does not close, or the estimate is far above n / 30.
  const std::vector<double> x = gen.series(a_for_tau(4000), 4000);
  EXPECT_GT(gamma_tau_int(x, x.size()), 4000.0 / stop_min_span);
  EXPECT_TRUE(std::isinf(gamma_tau_int(x, 1)));
  EXPECT_EQ(gamma_tau_int(std::vector<double>(1000, 2.0), 1000), 0.5);
}

// The rule's parts: fewer than 256 entries, a non-finite τ_int or a short span are not resolved,
// nor a τ_int that grew by more than 1.6× over the last doubling. The projection of an error
// that falls as 1/√k is the error; a non-finite error anywhere in the doubling is +inf.
TEST(AdaptiveStop, RuleParts) {
  EXPECT_FALSE(spans_enough(1, 255));
  EXPECT_FALSE(spans_enough(10, 299));  // < 30 τ_int
  EXPECT_TRUE(spans_enough(10, 300));
  EXPECT_FALSE(spans_enough(13, 389));  // 389 < 30 · 13
  EXPECT_TRUE(spans_enough(13, 390));
  EXPECT_FALSE(spans_enough(INFINITY, 1 << 20));
  EXPECT_FALSE(spans_enough(NAN, 1 << 20));
  EXPECT_TRUE(resolved(8000, [](std::size_t) { return 10.0; }));
  EXPECT_FALSE(resolved(8000, [](std::size_t k) { return k < 5000 ? 200.0 : 10.0; }));  // n/2 spans 20
  EXPECT_FALSE(resolved(8000, [](std::size_t k) { return k / 40.0; }));  // τ_int ∝ k: 2× over the doubling
  EXPECT_TRUE(resolved(8000, [](std::size_t k) { return k >= 8000 ? 60.0 : 40.0; }));  // 1.5×: within the bound
  EXPECT_FALSE(resolved(8000, [](std::size_t k) { return k >= 8000 ? 65.0 : 40.0; }));  // 1.625×
  EXPECT_NEAR(projected_relative_error(8000, [](std::size_t k) { return 0.02 * std::sqrt(8000.0 / k); }), 0.02, 1e-12);
  EXPECT_TRUE(std::isinf(projected_relative_error(8000, [](std::size_t k) { return k < 5000 ? INFINITY : 0.01; })));
}
