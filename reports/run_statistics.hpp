#pragma once
// Run statistics of the report: runs by state, particle-steps and core-hours spent (from
// the done runs' summaries), and the failures with their diagnostics.

#include <map>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"

namespace jamflow::reports {

struct RunStatistics {
  std::map<std::string, int> by_state;  ///< "done", "failed", "planned", ...
  int total = 0;
  double particle_steps = 0;  ///< Σ N · steps over done runs
  double core_hours = 0;      ///< Σ wall_s · threads / 3600 over done runs
  /// Σ cpu_s / 3600 over done runs (the CPU time they measured; under load less than the
  /// core-hours), a run from before cpu_s counted at wall_s · threads.
  double cpu_hours = 0;
  std::vector<std::string> failures;  ///< "<id>: <reason>"
};

RunStatistics run_statistics(const std::vector<campaign::RunRecord>& runs);

}  // namespace jamflow::reports
