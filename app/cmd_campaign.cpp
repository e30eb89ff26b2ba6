// `jamflow run`, `plan`, `status`, `table` and the hidden `worker`: thin wrappers over
// campaign/ that turn its errors into the exit codes of DESIGN.md §6.
#include <cstdio>

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>

#include "campaign/campaign.hpp"
#include "commands.hpp"

namespace jamflow::app {

namespace {

int report_input_error(const campaign::InputError& e) {
  for (const auto& p : e.problems) fmt::print(stderr, "error: {}\n", campaign::format_problem(p));
  fmt::print(stderr, "jamflow: {} problem(s); nothing was written\n", e.problems.size());
  return 2;
}

/// Runs `body`, mapping bad input to exit 2 and any other error to exit 1.
template <class F>
int guarded(const char* what, F&& body) {
  try {
    return body();
  } catch (const campaign::InputError& e) {
    return report_input_error(e);
  } catch (const std::exception& e) {
    fmt::print(stderr, "jamflow {}: {}\n", what, e.what());
    return 1;
  }
}

}  // namespace

int cmd_run(const RunOptions& o) {
  return guarded("run", [&] {
    const auto campaigns = campaign::load_campaigns(o.campaign_file);
    campaign::ExecuteOptions e;
    e.jobs = o.jobs;
    e.executor = o.executor;
    e.retry_failed = o.retry_failed;
    e.slurm_opts = o.slurm_opts;
    e.rerun_stale = o.rerun_stale;
    e.wait = !o.no_wait;
    return campaign::execute(campaigns, o.workspace, e);
  });
}

int cmd_plan(const PlanOptions& o) {
  return guarded("plan", [&] {
    const auto campaigns = campaign::load_campaigns(o.campaign_file);
    fmt::print("{}", campaign::plan_text(campaign::plan_json(campaigns, o.workspace)));
    return 0;
  });
}

int cmd_status(const StatusOptions& o) {
  return guarded("status", [&] {
    const std::string text =
        o.json ? campaign::status_json_report(o.workspace) : campaign::status_report(o.workspace);
    std::fwrite(text.data(), 1, text.size(), stdout);
    return 0;
  });
}

int cmd_table(const TableOptions& o) {
  return guarded("table", [&] {
    const campaign::WorkspaceReader ws(o.workspace);
    if (!o.campaign.empty()) {
      const auto names = ws.campaign_names();
      if (std::find(names.begin(), names.end(), o.campaign) == names.end()) {
        fmt::print(stderr, "jamflow table: --campaign {}: no such campaign in {} (known: {})\n", o.campaign,
                   o.workspace, fmt::join(names, ", "));
        return 2;
      }
    }
    const std::string csv =
        o.by_point ? campaign::table_by_point_csv(ws, o.campaign) : campaign::table_csv(ws, o.campaign);
    std::fwrite(csv.data(), 1, csv.size(), stdout);
    return 0;
  });
}

int cmd_worker(const WorkerOptions& o) {
  return guarded("worker", [&] {
    campaign::WorkerOptions w;
    w.workspace = o.workspace;
    w.run_ids = o.run_ids;
    w.task_list = o.task_list;
    w.task_index = o.task_index;
    w.checkpoint_interval_s = o.checkpoint_interval_s;
    w.retry_failed = o.retry_failed;
    w.rerun_stale = o.rerun_stale;
    return campaign::run_worker(w);
  });
}

}  // namespace jamflow::app
