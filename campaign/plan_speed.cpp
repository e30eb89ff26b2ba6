#include "campaign/plan_speed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace jamflow::campaign {
namespace {

// The engine of 2f3acb6 (README "Speed", "Current figures"): bench_engine on one thread, the
// median of five runs on a quiet host, 2026-12-21 20:52–20:57 UTC (two) and 21:28–21:30 UTC
// (three), every case of the bench. These are timed sheared steps (--particle-steps 3e8, after
// strain 2) on that one machine, not whole runs: the preparation before shear is outside them,
// as it is outside the plan's particle-steps (a whole run of strain 1 + 2 at bi N = 2401 ran at
// 1.62e8–1.66e8, 0.96× the step rate, since the FIRE preparation of revision 6).
// N = 2401: mono φ = 0.50 2.34e8 (2.24e8, 2.31e8, 2.34e8, 2.36e8, 2.39e8), bi φ = 0.80 1.72e8
// (1.69e8–1.73e8), φ = 0.82 1.45e8 (1.42e8–1.48e8), φ = 0.84 8.67e7 (8.60e7–8.78e7), φ = 0.86
// 5.82e7 (5.79e7–5.96e7); contacts per particle Z 0.04, 0.21, 0.52, 2.06, 3.62. Above jamming,
// bench case bi2401x (three runs, 21:43–21:45 UTC, alternating with φ = 0.86 at 5.83e7–5.93e7):
// φ = 0.90 4.69e7 (4.68e7–4.72e7; Z 4.54, a list build every 25 steps). The dispersity
// matters through φ alone here: what costs is the contacts per particle.
// (Until 2026-12-21 the table was that of c5ca259 with 637b6c4's near jamming, 2026-12-12/13:
// 2.31e8, 1.69e8, 1.46e8, 7.9e7, 5.34e7, and 0.85, 0.52 of the N = 2401 rate at N = 20000,
// 200 000; before 2026-12-13 that of 78fedba.)
constexpr std::array<std::array<double, 2>, 6> by_phi = {
    {{0.50, 2.34e8}, {0.80, 1.72e8}, {0.82, 1.45e8}, {0.84, 8.67e7}, {0.86, 5.82e7}, {0.90, 4.69e7}}};
// Rate at N relative to N = 2401 (bi φ = 0.80, same runs): 1.39e8 at 200 000 (1.30e8–1.42e8;
// 0.81, the pair loop and builds reading memory). At 20000 0.98 since d3d43fb (the
// per-particle arrays on different cache sets): 1.68e8 against 1.71e8 at N = 2401, medians of
// five runs of every case, 2026-12-21 23:31–23:37 UTC (N = 20000 1.67e8–1.71e8; the other
// cases within 3 % of the values here, N = 200 000 1.24e8–1.46e8, median 1.37e8: unchanged);
// before, 1.59e8 (1.52e8–1.59e8; 0.92).
// Below 2401, where each step's fixed costs weigh (bench cases bi64, bi256, bi512; four runs,
// 21:37–21:40 UTC, against 1.67e8–1.69e8, median 1.69e8, for N = 2401 in three of them):
// N = 64 1.41e8 (1.39e8–1.42e8), 256 1.61e8 (1.55e8–1.63e8), 512 1.635e8 (1.62e8–1.66e8).
// Below 64 taken as at 64 (the box must hold three cells of the contact range).
constexpr std::array<std::array<double, 2>, 6> by_N = {{{64, 1.41 / 1.69},
                                                        {256, 1.61 / 1.69},
                                                        {512, 1.635 / 1.69},
                                                        {2401, 1.0},
                                                        {20000, 1.68 / 1.71},
                                                        {200000, 1.39 / 1.72}}};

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
