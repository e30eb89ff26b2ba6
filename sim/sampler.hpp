#pragma once
// Sampling of the observables of DESIGN.md §2 (eqs. P:ex, S:calc and the reduced quantities)
// into time series, and the summary with block-averaging errors. Only what `measure` asks
// for is computed; the work counters prove it.

#include <vector>

#include <nlohmann/json.hpp>

#include "sim/block_average.hpp"
#include "sim/engine.hpp"
#include "sim/measure.hpp"
#include "sim/pair_forces.hpp"
#include "sim/peculiar_sums.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

/// Counts of the optional work actually done (a counter, not a timer).
struct WorkCounters {
  long long virial_evaluations = 0;  ///< force evaluations that accumulated the virial
  long long tracked_steps = 0;       ///< force evaluations that tracked new contacts
  long long profile_samples = 0;
  long long snapshots = 0;
  long long kinetic_samples = 0;
};

struct Sampler {
  static constexpr int profile_bins = 20;
  MeasureFlags flags;
  Series T, P, S, Z, rate;                 ///< per-sample values
  std::vector<Series> profile_sum, profile_count;  ///< per bin: Σ v_x and count, per sample
  long long new_contacts = 0;              ///< new contacts since the last sample
  std::vector<Snapshot> snapshots;
  WorkCounters work;

  explicit Sampler(const MeasureFlags& f = {});
  bool needs_virial() const { return flags.stress || flags.contacts; }
  bool needs_tracking() const { return flags.collisions; }
  bool needs_kinetics() const { return flags.stress || flags.temperature; }
  long long samples() const;

  /// One sample at the end of a step: `sums` from that step's force evaluation, `interval`
  /// the time since the previous sample (for the collision rate), `kinetic` the step's peculiar
  /// sums if it took them (velocity_verlet_step's EndChecks; the same bits), else computed here.
  void sample(const State& s, const PairSums& sums, double interval, const PeculiarSums* kinetic = nullptr);
  void take_snapshot(const State& s, double strain);

  /// The observables as {"mean", "err"} under the names of DESIGN.md §6.
  nlohmann::json observables(const Parameters& p, const Derived& d, double V) const;
  /// Per headline observable (P*, η*, T and T*, Z, collision rate; only those measured) the
  /// Γ-method span of its series, `<name>_correlation_times` = n / τ_int (0 when τ_int is not
  /// finite: the series is shorter than its correlations), and `<name>_err_resolved`, the
  /// adaptive stop's test (≥ 30 τ_int at every prefix n/2 … n, τ_int not growing), for P* and
  /// η* T's as well (their means are ratios with ⟨T⟩): whether the run is long enough for its
  /// own error bar to be trusted (README "Are the error bars right?").
  nlohmann::json resolution(const Parameters& p, const Derived& d, double V) const;
  /// Largest relative error among the requested headline observables as the adaptive stop sees
  /// it (projected_relative_error once every series is resolved, block_average.hpp); +inf while
  /// any of them is not.
  double worst_relative_error(const Parameters& p, const Derived& d, double V) const;
  VelocityProfile profile(double L) const;
  /// Per bin of y, the mean x-velocity over the samples (Σ v_x over the count, blocked jackknife).
  std::vector<MeanError> bin_velocities() const;
  /// Centre of bin b of y (y from the box centre, DESIGN.md §1).
  static double bin_centre(std::size_t b, double L) { return ((static_cast<double>(b) + 0.5) / profile_bins - 0.5) * L; }
};

}  // namespace jamflow::sim
