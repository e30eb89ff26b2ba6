// The SLURM executor: one job array per `jamflow run --executor slurm`. Each array task runs
// `jamflow worker` on its line of tasks.txt (one run, a bundle of short runs, or a whole
// continuation chain, which must run in order), on the shared workspace. The workspace's files
// stay the truth about every run; squeue is asked only whether tasks still occupy the queue.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "campaign/atomic_file.hpp"
#include "campaign/executors.hpp"
#include "campaign/slurm_queue.hpp"
#include "campaign/workspace_layout.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;

namespace {

std::atomic<int> waiting_stop{0};
extern "C" void on_wait_signal(int sig) { waiting_stop.store(sig); }

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The campaigns' `run.slurm` blocks merged (the first campaign naming a key wins).
nlohmann::json slurm_controls(const std::vector<Campaign>& campaigns) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& c : campaigns)
    if (c.run_controls.contains("slurm"))
      for (const auto& [k, v] : c.run_controls["slurm"].items())
        if (!out.contains(k)) out[k] = v;
  return out;
}

/// Array tasks: a continuation chain stays in one task (its runs must run in order), other
/// runs are bundled `bundle` at a time.
std::vector<std::vector<std::string>> make_tasks(const std::vector<Job>& jobs, int bundle) {
  std::vector<std::vector<std::string>> tasks;
  std::map<std::string, std::size_t> task_of;
  std::vector<std::size_t> open_bundle;  // tasks of independent runs still filling up
  for (const auto& j : jobs) {
    if (auto it = task_of.find(j.predecessor); !j.predecessor.empty() && it != task_of.end()) {
      tasks[it->second].push_back(j.id);
      task_of[j.id] = it->second;
      continue;
    }
    if (!open_bundle.empty() && static_cast<int>(tasks[open_bundle.back()].size()) < bundle && j.predecessor.empty()) {
      tasks[open_bundle.back()].push_back(j.id);
      task_of[j.id] = open_bundle.back();
      continue;
    }
    tasks.push_back({j.id});
    task_of[j.id] = tasks.size() - 1;
    if (j.predecessor.empty()) open_bundle.push_back(tasks.size() - 1);
  }
  return tasks;
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  return fmt::format("{:04}{:02}{:02}-{:02}{:02}{:02}-{}", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                     tm.tm_min, tm.tm_sec, ::getpid());
}

}  // namespace

int execute_slurm(const std::vector<Job>& all_jobs, const std::vector<Campaign>& campaigns, const fs::path& ws_in,
                  const ExecuteOptions& o) {
  const fs::path ws = fs::absolute(ws_in);
  const fs::path binary = o.jamflow_binary.empty() ? fs::read_symlink("/proc/self/exe") : fs::absolute(o.jamflow_binary);

  // Runs already queued or running in an earlier array are not submitted twice.
  const auto recorded = read_submitted_jobs(ws);
  std::map<std::string, std::string> queued;
  if (!recorded.empty()) {
    std::vector<std::string> ids;
    for (const auto& j : recorded) ids.push_back(j.job_id);
    if (auto states = squeue_states(ids)) queued = run_scheduler_states(recorded, *states);
  }
  std::vector<Job> jobs;
  for (const auto& j : all_jobs) {
    auto it = queued.find(j.id);
    if (it != queued.end() && is_active_state(it->second.substr(it->second.find(' ') + 1))) {
      fmt::print(stderr, "jamflow: run {} is already in the queue as {}\n", j.id, it->second);
      continue;
    }
    jobs.push_back(j);
  }
  if (jobs.empty()) {
    fmt::print(stderr, "jamflow: nothing to submit\n");
    return 0;
  }

  const nlohmann::json s = slurm_controls(campaigns);
  const auto tasks = make_tasks(jobs, s.value("bundle", 1));
  double interval = jobs.front().checkpoint_interval_s;
  for (const auto& j : jobs) interval = std::min(interval, j.checkpoint_interval_s);

  const fs::path dir = layout::slurm_dir(ws) / timestamp();
  fs::create_directories(dir);
  std::string task_lines;
  for (const auto& t : tasks) task_lines += fmt::format("{}\n", fmt::join(t, " "));
  write_file_atomic(dir / "tasks.txt", task_lines);

  std::string script = "#!/bin/bash\n";
  script += fmt::format("#SBATCH --job-name=jamflow-{}\n", campaigns.empty() ? "runs" : campaigns.front().name);
  script += fmt::format("#SBATCH --array=0-{}{}\n", tasks.size() - 1,
                        s.contains("array_throttle") ? fmt::format("%{}", s["array_throttle"].get<int>()) : "");
  script += fmt::format("#SBATCH --output={}/task-%A_%a.out\n", dir.string());
  script += "#SBATCH --open-mode=append\n#SBATCH --requeue\n";
  for (const char* k : {"partition", "time", "account"})
    if (s.contains(k)) script += fmt::format("#SBATCH --{}={}\n", k, s[k].get<std::string>());
  if (s.contains("extra"))
    for (const auto& line : s["extra"]) script += fmt::format("#SBATCH {}\n", line.get<std::string>());
  for (const auto& line : o.slurm_opts) script += fmt::format("#SBATCH {}\n", line);
  script +=
      "# Each array task runs the runs of its line of tasks.txt. A requeued, preempted or resubmitted task\n"
      "# resumes every unfinished run from its last checkpoint; finished runs are skipped.\n";
  std::vector<std::string> args = worker_arguments(binary, ws, interval, o);
  std::string cmd;
  for (const auto& a : args) cmd += shell_quote(a) + " ";
  script += fmt::format("exec {}--task-list {} --task-index \"$SLURM_ARRAY_TASK_ID\"\n", cmd,
                        shell_quote((dir / "tasks.txt").string()));
  write_file_atomic(dir / "job.sbatch", script);

  const ShellResult r = shell(fmt::format("sbatch --parsable {} 2>&1", shell_quote((dir / "job.sbatch").string())));
  const std::string job_id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.status != 0 || job_id.empty() || job_id.find_first_not_of("0123456789") != std::string::npos) {
    fmt::print(stderr, "jamflow: sbatch failed (exit {}): {}\n", r.status, r.out);
    return 1;
  }
  append_submitted_job(ws, {job_id, dir, tasks, static_cast<double>(std::time(nullptr))});
  fmt::print(stderr, "jamflow: submitted {} run(s) as SLURM array job {} ({} task(s)); script {}\n", jobs.size(), job_id,
             tasks.size(), (dir / "job.sbatch").string());
  if (!o.wait) return 0;

  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = on_wait_signal;
  sigemptyset(&sa.sa_mask);
  waiting_stop.store(0);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  std::string last;
  int failures = 0;
  while (!waiting_stop.load()) {
    const auto states = squeue_states({job_id});
    if (!states) {
      if (++failures >= 5) {
        fmt::print(stderr, "jamflow: squeue keeps failing; stopped waiting for job {}\n", job_id);
        break;
      }
    } else {
      failures = 0;
      std::map<std::string, int> count;
      bool active = false;
      for (const auto& [task, st] : *states) {
        ++count[st];
        active = active || is_active_state(st);
      }
      std::size_t done = 0;
      for (const auto& j : jobs) done += fs::exists(layout::run_dir(ws, j.id) / layout::summary);
      std::string line;
      for (const auto& [st, n] : count) line += fmt::format(" {} {}", n, st);
      line = fmt::format("jamflow: job {}:{}; runs done {}/{}", job_id, line, done, jobs.size());
      if (line != last) fmt::print(stderr, "{}\n", line);
      last = line;
      if (!active) break;
    }
    for (int i = 0; i < 20 && !waiting_stop.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (const int sig = waiting_stop.load()) {
    fmt::print(stderr, "jamflow: stopped waiting; job {} keeps running (scancel {} stops it)\n", job_id, job_id);
    return 128 + sig;
  }
  int unfinished = 0;
  for (const auto& j : jobs)
    if (!fs::exists(layout::run_dir(ws, j.id) / layout::summary)) {
      ++unfinished;
      fmt::print(stderr, "jamflow: run {} did not finish in job {} (rerun resumes it)\n", j.id, job_id);
    }
  return unfinished ? 1 : 0;
}

}  // namespace jamflow::campaign
