#include "reports/run_statistics.hpp"

#include <fmt/core.h>

namespace jamflow::reports {

RunStatistics run_statistics(const std::vector<campaign::RunRecord>& runs) {
  RunStatistics s;
  for (const auto& r : runs) {
    ++s.total;
    ++s.by_state[campaign::to_string(r.state)];
    if (r.state == campaign::RunState::failed)
      s.failures.push_back(fmt::format("{}: {}", r.id, r.reason));
    if (r.state != campaign::RunState::done || !r.summary.is_object()) continue;
    const double N = r.params.value("N", 0.0);
    const double threads = r.params.value("threads", 1.0);
    s.particle_steps += N * r.summary.value("steps", 0.0);
    const double core_s = r.summary.value("wall_s", 0.0) * threads;
    s.core_hours += core_s / 3600.0;
    s.cpu_hours += r.summary.value("cpu_s", core_s) / 3600.0;
  }
  return s;
}

}  // namespace jamflow::reports
