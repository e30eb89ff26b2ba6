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
};

}  // namespace jamflow::sim
