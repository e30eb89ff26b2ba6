#include "campaign/plan_speed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace jamflow::campaign {
namespace {

// The engine of c5ca259 (README "Speed", table "Engine of c5ca259: list builds 2–3× cheaper"):
// bench_engine run side by side with the engine before it on quiet cores (every other process
// stopped), 2026-12-12 22:25–22:57 UTC, one thread, the median of the listed runs of each case.
// These are timed sheared steps (--particle-steps 3e8–6e8) on that one machine, not whole runs:
// the preparation before shear is outside them, as it is outside the plan's particle-steps
// (a whole run of strain 1 + 2 at bi N = 2401 ran at 1.35e8–1.38e8, 0.8× the step rate).
// N = 2401: mono φ = 0.50 2.31e8 (2.28e8, 2.31e8, 2.31e8, 2.34e8), bi φ = 0.80 1.69e8 (1.59e8,
// 1.65e8, 1.67e8, three at 1.71e8–1.73e8); contacts per particle Z 0.04 / 0.21. The dispersity
// matters through φ alone here: what costs is the contacts per particle.
// Near jamming the engine of 637b6c4 (two passes per block of pairs where contacts are
// frequent, README "Engine of 637b6c4"), scaled to that day by ratios measured side by side on
// 2026-12-13: bi φ = 0.84 (Z 2.06) 5.095e7 × 1.55 (the median of nine new/old ratios, 1.33–1.90)
// = 7.9e7; bi φ = 0.82 (Z 0.52) at 0.866 of φ = 0.80's rate (1.35e8–1.36e8 against 1.55e8–1.58e8
// alternately, 06:59 UTC) = 1.46e8 (log-linear between 0.80 and 0.84 would say 1.16e8); bi
// φ = 0.86 (Z 3.63, a build every 45 steps) at 0.676 of φ = 0.84's rate (5.46e7, 5.70e7, 5.66e7
// against 8.64e7, 8.37e7, 5.96e7 alternately, 08:38 UTC; the ratio of the medians) = 5.34e7.
// (Until 2026-12-13 the table was the older engine's, 78fedba, 17:47 UTC: 1.77e8, 1.50e8,
// 4.39e7, and 1.23e8, 7.83e7 at N = 20000, 200 000; then c5ca259's with 5.095e7 at φ = 0.84.)
constexpr std::array<std::array<double, 2>, 5> by_phi = {
    {{0.50, 2.31e8}, {0.80, 1.69e8}, {0.82, 1.46e8}, {0.84, 7.9e7}, {0.86, 5.34e7}}};
// Rate at N relative to N = 2401 (bi φ = 0.80, same measurement): 1.43e8 at 20000 (1.43e8,
// 1.43e8, 1.53e8; 0.85), 8.765e7 at 200 000 (8.4e7, 8.62e7, 8.91e7, 1.00e8; 0.52, memory-bound).
// Below 2401 there is no measurement: taken as 2401.
constexpr std::array<std::array<double, 2>, 3> by_N = {{{2401, 1.0}, {20000, 1.43 / 1.69}, {200000, 0.8765 / 1.69}}};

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
  std::array<std::array<double, 2>, 3> logN = by_N;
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
