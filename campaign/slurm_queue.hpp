#pragma once
// What the workspace records about SLURM submissions (slurm/jobs.json) and what the scheduler
// says about them: one `squeue -t all` call. The scheduler's word is only a hint about queued
// work; whether a run is done is decided by its files.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamflow::campaign {

struct SubmittedJob {
  std::string job_id;                          ///< the array's job id, e.g. "12"
  std::filesystem::path dir;                   ///< slurm/<stamp>/ with job.sbatch, tasks.txt
  std::vector<std::vector<std::string>> tasks; ///< run ids of array task i
  double submitted = 0;
};

std::vector<SubmittedJob> read_submitted_jobs(const std::filesystem::path& ws);
void append_submitted_job(const std::filesystem::path& ws, const SubmittedJob& job);

/// State of every array task of the given jobs ("12_3" -> "PENDING"), from one
/// `squeue -h -t all -o "%i %T" -j ...` call; nullopt when squeue is missing or fails.
std::optional<std::map<std::string, std::string>> squeue_states(const std::vector<std::string>& job_ids);

/// Latest scheduler state per run id ("12_3 RUNNING"), for runs of recorded jobs.
std::map<std::string, std::string> run_scheduler_states(const std::vector<SubmittedJob>& jobs,
                                                        const std::map<std::string, std::string>& states);

/// Output of a shell command (stdout), and its exit status.
struct ShellResult {
  int status = -1;
  std::string out;
};
ShellResult shell(const std::string& command);

/// True for the states in which a task still occupies the queue.
bool is_active_state(const std::string& state);

}  // namespace jamflow::campaign
