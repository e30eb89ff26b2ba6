#pragma once
// The engine speed `jamflow plan` assumes for each run (README "Commands", plan): a built-in
// table of single-core rates against φ and N measured by bench/bench_engine, scaled to the
// workspace's machine by the done runs of the nearest φ when there are any.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamflow::campaign {

/// One done run's measured rate: particle-steps per second per core (measured_rate), at its
/// φ and N.
struct SpeedSample {
  double phi = 0;
  double N = 0;
  double rate = 0;
};

/// Built-in single-core rate (particle-steps per CPU second) of a run at φ and N: bench_engine's
/// sheared steps on the quiet machine, engine of 35df121 (README "Speed"), τ_c* = 1.11e-3,
/// Δt = 0.2, skin 0.2. Log-linear in φ between the measured points, log-log in N, clamped at the
/// table's ends.
double table_speed(double phi, double N);

/// A done run's particle-steps per CPU second, from its summary: particle_steps_per_s × wall_s
/// / cpu_s (its particle-steps over the CPU seconds of all its threads: what a core gave it,
/// however loaded the machine was), or particle_steps_per_s / threads for runs without cpu_s.
/// 0 when the summary has no rate.
double measured_rate(const nlohmann::json& summary, int threads);

struct SpeedModel {
  std::vector<SpeedSample> samples;  ///< the workspace's done runs (may be empty)

  /// Rate for a run at φ and N: table_speed(φ, N) × the median of measured / table over the
  /// done runs whose φ is nearest to this φ (the machine and whatever the table misses at that
  /// φ: contacts, Δt, τ_c); table_speed alone without done runs.
  double speed(double phi, double N) const;
  /// "assumed (…)" or "measured: …", for the plan's output.
  std::string source() const;
};

}  // namespace jamflow::campaign
