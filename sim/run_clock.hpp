#pragma once
// Where a run stands in its protocol: stage and step counters. Decisions depend only on
// these integers (never on wall time), so a resumed run takes the same path bit for bit.

namespace jamflow::sim {

enum class Stage : long long { equilibrate = 1, sample = 2, done = 3 };

struct RunClock {
  Stage stage = Stage::equilibrate;
  long long sheared_steps = 0;  ///< steps since shear started
  long long sample_steps = 0;   ///< steps since sampling started
  long long prep_steps = 0;     ///< integration steps of the preparation
  double wall_before = 0;       ///< wall seconds spent in earlier sessions (resumed runs)
  double cpu_before = 0;        ///< CPU seconds spent in earlier sessions (run_cpu_seconds)
  long long steps_before = 0;   ///< integration steps done in earlier sessions
  /// What the preparation's overlap removal reached (the summary's "preparation"): its force
  /// evaluations (−1: not known — a continuation run, or a checkpoint older than the record)
  /// and the elastic energy per particle it left.
  long long overlap_removal_steps = -1;
  double overlap_energy_per_particle = 0;
};

}  // namespace jamflow::sim
