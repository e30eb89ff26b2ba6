#pragma once
// Engine entry points beyond the public header, for the engine's own tests and benchmarks.

#include "sim/engine.hpp"
#include "sim/sampler.hpp"

namespace jamflow::sim {

/// run() that also reports the optional work done (the measure-omission test).
RunOutcome run_counted(const Parameters& p, const RunOptions& options, WorkCounters* work);

}  // namespace jamflow::sim
