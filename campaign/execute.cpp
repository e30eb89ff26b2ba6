// execute(): registers the campaigns in the workspace, decides which runs need executing, and
// hands them to the local or SLURM executor.
#include <set>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/executors.hpp"
#include "campaign/workspace_index.hpp"
#include "campaign/workspace_writer.hpp"

namespace jamflow::campaign {

int execute(const std::vector<Campaign>& campaigns, const std::filesystem::path& ws, const ExecuteOptions& o) {
  register_campaigns(campaigns, ws);
  std::map<std::string, IndexEntry> state;
  for (auto& e : scan_workspace(ws, true)) state.emplace(e.id, std::move(e));

  std::vector<Job> jobs;
  std::set<std::string> seen;
  std::size_t done = 0, failed = 0, corrupt = 0, stale = 0, total = 0;
  for (const auto& c : campaigns) {
    const double interval = c.run_controls.value("checkpoint_interval_s", 300.0);
    const std::set<std::string> keys = naming_keys(c);
    for (const auto& r : c.runs) {
      if (!seen.insert(r.id).second) continue;
      ++total;
      const auto it = state.find(r.id);
      const RunState s = it == state.end() ? RunState::planned : it->second.state;
      bool run = s == RunState::planned || s == RunState::running;
      switch (s) {
        case RunState::done: ++done; break;
        case RunState::failed:
          run = o.retry_failed;
          if (!run) { ++failed; fmt::print(stderr, "jamflow: run {} failed earlier ({}); --retry-failed reruns it\n", r.id, it->second.reason); }
          break;
        case RunState::corrupt:
          run = o.retry_failed;
          if (!run) { ++corrupt; fmt::print(stderr, "jamflow: run {} is CORRUPT: {}; --retry-failed recomputes it\n", r.id, it->second.reason); }
          break;
        case RunState::stale:
          run = o.rerun_stale;
          if (!run) { ++stale; fmt::print(stderr, "jamflow: run {} is stale ({}); --rerun-stale recomputes it\n", r.id, it->second.reason); }
          break;
        default: break;
      }
      if (run)
        jobs.push_back({r.id, r.params.value("predecessor", std::string()), interval, run_label(keys, r.params),
                        r.params.value("threads", 1)});
    }
  }
  fmt::print(stderr, "jamflow: {} run(s): {} done, {} to run{}{}{}\n", total, done, jobs.size(),
             failed ? fmt::format(", {} failed", failed) : "", corrupt ? fmt::format(", {} corrupt", corrupt) : "",
             stale ? fmt::format(", {} stale", stale) : "");
  int code = 0;
  if (!jobs.empty())
    code = o.executor == "slurm" ? execute_slurm(jobs, campaigns, ws, o) : execute_local(jobs, ws, o);
  scan_workspace(ws, true);  // leave the index up to date for `status`
  if (code == 0 && (failed || corrupt)) code = 1;
  return code;
}

}  // namespace jamflow::campaign
