#pragma once
// Engine entry points beyond the public header, for the engine's own tests and benchmarks.

#include "sim/engine.hpp"
#include "sim/sampler.hpp"

namespace jamflow::sim {

/// run() that also reports the optional work done (the measure-omission test) and, for the
/// restart tests, behaves as if stop_signal were raised before sheared step `stop_at_step`.
RunOutcome run_counted(const Parameters& p, const RunOptions& options, WorkCounters* work,
                       long long stop_at_step = -1);

}  // namespace jamflow::sim
