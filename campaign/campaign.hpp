#pragma once
// The public surface of campaign/: JSON campaigns, their expansion into runs, run identity,
// the workspace on disk (DESIGN.md §6), executors and the tidy table. The project's one atomic
// file writer is public too, in campaign/atomic_file.hpp.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamflow::campaign {

/// One problem in an input file: which file, where (JSON pointer), what value, and why.
struct Problem {
  std::string file;
  std::string pointer;  ///< e.g. "/sweep/product/0/phi"
  std::string value;    ///< the offending value as JSON text
  std::string message;  ///< e.g. "unknown key \"ph\" (did you mean \"phi\"?)"
};

/// Bad input: every problem found. Callers print them and exit 2; nothing is written.
struct InputError : std::runtime_error {
  explicit InputError(std::vector<Problem> problems);
  std::vector<Problem> problems;
};

/// One run of a campaign: its id and fully resolved parameters (sim::parameters_to_json).
struct RunSpec {
  std::string id;
  nlohmann::json params;
};

/// A validated, expanded campaign.
struct Campaign {
  std::string name;
  std::string description;
  std::filesystem::path file;
  nlohmann::json source;    ///< the campaign as written (stored in WORKSPACE/campaigns/)
  nlohmann::json run_controls;  ///< the `run` block: checkpoint_interval_s, slurm
  std::vector<RunSpec> runs;    ///< in dependency order for the continuation protocol
};

/// Loads, validates and expands a campaign file; a file with `include` yields every included
/// campaign (recursively). Throws InputError.
std::vector<Campaign> load_campaigns(const std::filesystem::path& file);

/// Run identity (DESIGN.md §6): first 16 hex digits of SHA-256 of the canonical JSON of the
/// resolved parameters (keys sorted, numbers as shortest round-trip strings).
std::string run_id(const nlohmann::json& resolved_params);

enum class RunState { planned, running, done, failed, corrupt, stale };
std::string to_string(RunState s);

struct RunRecord {
  std::string id;
  RunState state;
  std::string campaign;   ///< first campaign that asked for it
  std::string reason;     ///< failure or corruption diagnostic
  nlohmann::json params;
  nlohmann::json summary;  ///< summary.json when done
};

/// Read-only view of a workspace: what reports and `status`/`table` use.
class WorkspaceReader {
 public:
  explicit WorkspaceReader(std::filesystem::path dir);
  const std::filesystem::path& dir() const { return dir_; }
  std::vector<RunRecord> runs() const;  ///< every run found (index, rebuilt by scan if needed)
  std::vector<std::string> campaign_names() const;
  std::vector<std::string> run_ids_of(const std::string& campaign_name) const;
  std::filesystem::path run_dir(const std::string& id) const;
  std::filesystem::path result_file(const std::string& id) const;  ///< runs/<id>/result.h5

 private:
  std::filesystem::path dir_;
};

/// Tidy CSV (DESIGN.md §6 `jamflow table`): one row per done run, parameter columns, then
/// each observable and its `_err` column. `campaign_name` empty = every done run.
std::string table_csv(const WorkspaceReader& ws, const std::string& campaign_name = "");
/// `jamflow table --by-point`: one row per state point (every parameter but seed and predecessor), its
/// replicas combined (docs/campaign-schema.md): the seeds' plain mean, the larger of the
/// propagated bar and the seeds' standard error, and χ²/dof of the seeds against their bars.
std::string table_by_point_csv(const WorkspaceReader& ws, const std::string& campaign_name = "");

struct ExecuteOptions {
  int jobs = 1;
  std::string executor = "local";  ///< "local" | "slurm"
  bool retry_failed = false;       ///< rerun failed (and corrupt) runs from scratch
  std::vector<std::string> slurm_opts;
  bool rerun_stale = false;        ///< rerun runs computed by another engine version
  bool wait = true;                ///< slurm: wait until the submitted array has left the queue
  /// The `jamflow` executable whose `worker` subcommand runs each run (default: this process's
  /// own executable, /proc/self/exe).
  std::filesystem::path jamflow_binary;
};

/// Runs every run of the campaigns that is not done (resuming from checkpoints). Returns the
/// process exit code: 0 all done, 1 some run failed, 130/143 interrupted by SIGINT/SIGTERM.
int execute(const std::vector<Campaign>& campaigns, const std::filesystem::path& workspace,
            const ExecuteOptions& options);

/// The hidden `jamflow worker` subcommand: runs the given runs of a workspace one after the
/// other in this process, each under its lock (what local child processes and SLURM array
/// tasks execute). Returns 0 all done or skipped, 1 a run failed or is blocked by a failed
/// predecessor, 75 a run was locked by another process, 130/143 interrupted (checkpointed).
struct WorkerOptions {
  std::filesystem::path workspace;
  std::vector<std::string> run_ids;
  std::filesystem::path task_list;  ///< SLURM: file with one line of run ids per array task
  int task_index = -1;              ///< line of task_list (SLURM_ARRAY_TASK_ID)
  double checkpoint_interval_s = 300;
  bool retry_failed = false;
  bool rerun_stale = false;
};
int run_worker(const WorkerOptions& options);

/// `jamflow status`: counts by state and one row per run; polls the scheduler at most once
/// (`squeue -t all`) when SLURM jobs are recorded in the workspace. Refreshes index.jsonl.
nlohmann::json status_json(const std::filesystem::path& workspace);
std::string status_text(const nlohmann::json& status);
/// The same text as status_text(status_json(workspace)), built without the JSON document.
std::string status_report(const std::filesystem::path& workspace);
/// The same document as status_json(workspace), written as text straight from the snapshot
/// (one run per line): what `status --json` prints; building the nlohmann document for
/// 100 000 runs took 2.4 s.
std::string status_json_report(const std::filesystem::path& workspace);

/// `jamflow plan`: what `run` would do, without writing anything.
nlohmann::json plan_json(const std::vector<Campaign>& campaigns, const std::filesystem::path& workspace);
std::string plan_text(const nlohmann::json& plan);

/// One line per problem: "file: /pointer = value: message".
std::string format_problem(const Problem& p);

}  // namespace jamflow::campaign
