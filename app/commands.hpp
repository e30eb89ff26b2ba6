#pragma once
// One function per `jamflow` subcommand. main.cpp parses the command line (CLI11) into these
// option structs and dispatches; each cmd_*.cpp chains the libraries. Each returns the exit
// code of DESIGN.md §6: 0 success, 1 a run or fit failed, 2 bad input, 130/143 interrupted.

#include <string>
#include <vector>

namespace jamflow::app {

struct SimOptions {
  std::string params_file;           ///< optional PARAMS.json
  std::vector<std::string> sets;     ///< --set key=value
  std::string out_dir;               ///< optional --out DIR: write result.h5/checkpoints there
};
int cmd_sim(const SimOptions& o);

struct RunOptions {
  std::string campaign_file;
  std::string workspace = "workspace";
  int jobs = 1;
  std::string executor = "local";
  bool retry_failed = false;
  std::vector<std::string> slurm_opts;
  bool rerun_stale = false;          ///< recompute runs of another engine version
  bool no_wait = false;              ///< slurm: submit and return without waiting
};
int cmd_run(const RunOptions& o);

/// Hidden `jamflow worker`: executes runs of a workspace (local child processes, SLURM tasks).
struct WorkerOptions {
  std::string workspace = "workspace";
  std::vector<std::string> run_ids;
  std::string task_list;             ///< SLURM: tasks.txt, one line of run ids per task
  int task_index = -1;
  double checkpoint_interval_s = 300;
  bool retry_failed = false;
  bool rerun_stale = false;
};
int cmd_worker(const WorkerOptions& o);

struct PlanOptions {
  std::string campaign_file;
  std::string workspace = "workspace";
};
int cmd_plan(const PlanOptions& o);

struct StatusOptions {
  std::string workspace = "workspace";
  bool json = false;
};
int cmd_status(const StatusOptions& o);

struct TableOptions {
  std::string workspace = "workspace";
  std::string campaign;
  bool by_point = false;
};
int cmd_table(const TableOptions& o);

struct FitOptions {
  std::string table_file;
  std::string model;
  std::vector<std::string> where;    ///< col=value
  std::string x = "phi", y, err;
  std::string window;                ///< lo:hi
  std::vector<std::string> fix;      ///< k=v
  std::string tau_col = "tau_c";
  bool free_exponents = false;
  std::string plot_data, out;
};
int cmd_fit(const FitOptions& o);

struct ReportOptions {
  std::string workspace = "workspace";
  std::string out = "paper-report";
};
int cmd_report(const ReportOptions& o);

struct ReproduceOptions {
  std::string scale = "quick";
  std::string out = "paper-report";
  std::string workspace;             ///< default OUT/workspace
  int jobs = 1;
  std::string executor = "local";
};
int cmd_reproduce_paper(const ReproduceOptions& o);

/// Exit code and message for a subcommand that is not built yet.
int not_implemented(const std::string& name);

}  // namespace jamflow::app
