#pragma once
// The two executors behind execute(): a pool of local `jamflow worker` child processes, and
// SLURM job arrays whose tasks run the same worker.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"

namespace jamflow::campaign {

/// One run to execute, as the executors see it.
struct Job {
  std::string id;
  std::string predecessor;  ///< continuation: must be done before this one starts
  double checkpoint_interval_s = 300;
  nlohmann::json label;     ///< a few parameters, for log lines
};

/// Short "phi=0.8 tau_c=0.00111 ..." text of a run's label.
std::string describe(const nlohmann::json& label);

/// The keys runs of a campaign are named by in logs and plans: N, phi, e, tau_c, seed, and
/// every other key whose value differs between the campaign's runs (dt, dispersity…; not the
/// predecessor id), so that two runs never print as the same line.
std::set<std::string> naming_keys(const Campaign& c);
/// The run's values of those keys (the Job label).
nlohmann::json run_label(const std::set<std::string>& keys, const nlohmann::json& params);

/// Argument vector of `jamflow worker` for the given runs.
std::vector<std::string> worker_arguments(const std::filesystem::path& binary, const std::filesystem::path& ws,
                                          double checkpoint_interval_s, const ExecuteOptions& o);

/// Runs the jobs with up to options.jobs worker processes. Exit code as execute().
int execute_local(const std::vector<Job>& jobs, const std::filesystem::path& ws, const ExecuteOptions& options);

/// Submits the jobs as one SLURM array (chains kept in one task) and, with options.wait,
/// waits for it. Exit code as execute().
int execute_slurm(const std::vector<Job>& jobs, const std::vector<Campaign>& campaigns,
                  const std::filesystem::path& ws, const ExecuteOptions& options);

}  // namespace jamflow::campaign
