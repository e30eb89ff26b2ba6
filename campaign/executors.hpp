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
  int threads = 1;          ///< OpenMP threads the run asks for (parameter `threads`)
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

/// Whether the local workers should wait passively at OpenMP barriers (and at the run's team's,
/// sim/step_team.hpp, which honours OMP_WAIT_POLICY too): when `concurrent` runs of up to
/// `max_threads` threads each would put more threads than `cores` on the machine, the default
/// (spinning) waits make a thread without a core stall its partner at every barrier of every
/// step. Measured on 2 cores, two 2-thread runs of N = 20000 at once: 7.3e7 particle-steps/s
/// together spinning, 2.5e8 passive (README "Threads and --jobs"). Not when the user chose a
/// policy (OMP_WAIT_POLICY set), and not for one-thread runs (they open no OpenMP region).
bool workers_wait_passively(int concurrent, int max_threads, unsigned cores, bool user_chose_policy);

/// The environment a worker starts with: `base` (NAME=VALUE entries), plus
/// OMP_WAIT_POLICY=passive when `passive`.
std::vector<std::string> worker_environment(const char* const* base, bool passive);

/// Runs the jobs with up to options.jobs worker processes. Exit code as execute().
int execute_local(const std::vector<Job>& jobs, const std::filesystem::path& ws, const ExecuteOptions& options);

/// Submits the jobs as one SLURM array (chains kept in one task) and, with options.wait,
/// waits for it. Exit code as execute().
int execute_slurm(const std::vector<Job>& jobs, const std::vector<Campaign>& campaigns,
                  const std::filesystem::path& ws, const ExecuteOptions& options);

}  // namespace jamflow::campaign
