#include "campaign/plan_speed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace jamflow::campaign {
namespace {

// The engine of edf13af (README "Speed", "Engine of c649398 and edf13af": the list keeps byte
// offsets, pass one tests two pairs at a time, the drift reads each value once): bench_engine
// on one thread, the median of five runs of every case of the bench, 2026-12-22 08:49–08:54
// UTC. These are timed sheared steps (--particle-steps 3e8, after strain 2) on that one
// machine, not whole runs: the preparation before shear is outside them, as it is outside the
// plan's particle-steps (a whole run of strain 1 + 2 at bi N = 2401 runs at ~0.96× the step
// rate since the FIRE preparation of revision 6).
// N = 2401: mono φ = 0.50 3.45e8 (2.58e8–3.47e8: f66e63b, whose pair scan's AVX clone sped up
// the list builds a dilute run does every 47 steps, five runs at 09:05 UTC, one in a slow moment of
// the host; bi φ = 0.80 2.16e8 in the same runs; edf13af gave 3.28e8, 3.27e8–3.31e8), bi φ = 0.80 2.19e8 (2.15e8–2.21e8),
// φ = 0.82 1.80e8 (1.79e8–1.89e8), φ = 0.84 1.01e8 (9.91e7–1.03e8), φ = 0.86 6.68e7
// (6.54e7–6.72e7), above jamming φ = 0.90 5.24e7 (5.21e7–5.29e7; bench case bi2401x, a list
// build every 25 steps); contacts per particle Z 0.04, 0.21, 0.52, 2.06, 3.62, 4.54. The
// dispersity matters through φ alone here: what costs is the contacts per particle.
// (Before: c649398's, 08:04–08:10 UTC: 2.80e8, 1.95e8, 1.67e8, 9.47e7, 6.36e7, 5.07e7, and 0.74,
// 0.88, 0.96, 0.93, 0.76 in N; 35df121's and 6b3beaa's, 2026-12-22: 2.77e8, 1.83e8, 1.48e8,
// 8.97e7, 6.03e7, 4.77e7, and 0.77, 0.89, 0.96, 0.92, 0.80; 2f3acb6's, 2026-12-21: 2.34e8, 1.72e8,
// 1.45e8, 8.67e7, 5.82e7, 4.69e7, and 0.83, 0.95, 0.97, 0.92, 0.81; c5ca259's with 637b6c4's near
// jamming, 2026-12-12/13; before that 78fedba's.)
constexpr std::array<std::array<double, 2>, 6> by_phi = {
    {{0.50, 3.45e8}, {0.80, 2.19e8}, {0.82, 1.80e8}, {0.84, 1.01e8}, {0.86, 6.68e7}, {0.90, 5.24e7}}};
// Rate at N relative to N = 2401 (bi φ = 0.80, same runs): N = 64 1.70e8 (1.70e8–1.71e8),
// 256 2.03e8 (2.01e8–2.04e8), 512 2.10e8 (2.02e8–2.14e8), where each step's fixed costs weigh;
// 20000 2.02e8 (2.02e8–2.03e8), 200 000 1.75e8 (1.21e8–1.84e8, the low one a slow moment of the
// host: the pair loop and builds reading memory). Below 64 taken as at 64 (the box must hold
// three cells of the contact range).
constexpr std::array<std::array<double, 2>, 6> by_N = {{{64, 1.70 / 2.19},
                                                        {256, 2.03 / 2.19},
                                                        {512, 2.10 / 2.19},
                                                        {2401, 1.0},
                                                        {20000, 2.02 / 2.19},
                                                        {200000, 1.75 / 2.19}}};

/// Piecewise-linear interpolation of log y in x (clamped), x increasing.
template <std::size_t K>
double log_interp(const std::array<std::array<double, 2>, K>& t, double x) {
  if (x <= t.front()[0]) return t.front()[1];
  if (x >= t.back()[0]) return t.back()[1];
  std::size_t k = 1;
  while (t[k][0] < x) ++k;
  if (t[k][0] == x) return t[k][1];  // a measured point exactly, not through exp(log)
  const double w = (x - t[k - 1][0]) / (t[k][0] - t[k - 1][0]);
  return std::exp((1 - w) * std::log(t[k - 1][1]) + w * std::log(t[k][1]));
}

}  // namespace

double measured_rate(const nlohmann::json& summary, int threads) {
  auto number = [&](const char* key) {
    return summary.contains(key) && summary[key].is_number() ? summary[key].get<double>() : 0.0;
  };
  const double rate = number("particle_steps_per_s"), wall = number("wall_s"), cpu = number("cpu_s");
  if (rate <= 0) return 0;
  if (wall > 0 && cpu > 0) return rate * wall / cpu;
  return rate / std::max(1, threads);
}

double table_speed(double phi, double N) {
  auto logN = by_N;
  for (auto& row : logN) row[0] = std::log(row[0]);
  return log_interp(by_phi, phi) * log_interp(logN, std::log(std::max(N, 1.0)));
}

double SpeedModel::speed(double phi, double N) const {
  if (samples.empty()) return table_speed(phi, N);
  double nearest = std::numeric_limits<double>::infinity();
  for (const SpeedSample& s : samples) nearest = std::min(nearest, std::abs(s.phi - phi));
  std::vector<double> ratios;
  for (const SpeedSample& s : samples)
    if (std::abs(s.phi - phi) <= nearest + 1e-12) ratios.push_back(s.rate / table_speed(s.phi, s.N));
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<long>(ratios.size() / 2), ratios.end());
  return table_speed(phi, N) * ratios[ratios.size() / 2];
}

std::string SpeedModel::source() const {
  if (samples.empty())
    return "assumed: bench_engine's single-core table against phi and N (no done run in the workspace to measure it from)";
  return fmt::format("measured: the table scaled by {} done run(s) in the workspace, per run from those of the nearest phi",
                     samples.size());
}

}  // namespace jamflow::campaign
