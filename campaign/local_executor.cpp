// The local executor: up to --jobs `jamflow worker` child processes, one run each. Child
// processes (rather than threads) give each run its own flock, isolate a crash or SIGKILL to
// one run, and execute exactly the code a SLURM array task executes.
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "campaign/atomic_file.hpp"
#include "campaign/executors.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/run_state.hpp"
#include "campaign/workspace_layout.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<int> parent_stop{0};
extern "C" void on_parent_signal(int sig) { parent_stop.store(sig); }

constexpr int exit_busy = 75;  // worker: the run is locked by another process

/// Starts `args` with the environment `env` (both prepared before the fork: nothing after it
/// allocates).
pid_t spawn(const std::vector<std::string>& args, const std::vector<std::string>& env) {
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // Die with the parent: a SIGKILLed `jamflow run` must not leave runs computing unseen.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(137);
  ::execve(argv[0], argv.data(), envp.data());
  ::_exit(127);
}

struct Active {
  Job job;
  Clock::time_point started;
};

std::string format_duration(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  const long t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60) : fmt::format("{}:{:02}", t / 60, t % 60);
}

}  // namespace

std::string describe(const nlohmann::json& label) {
  std::vector<std::string> parts;
  for (const auto& [k, v] : label.items())
    parts.push_back(fmt::format("{}={}", k, v.is_string() ? v.get<std::string>() : v.dump()));
  return fmt::format("{}", fmt::join(parts, " "));
}

std::set<std::string> naming_keys(const Campaign& c) {
  std::set<std::string> keys = {"N", "phi", "e", "tau_c", "seed"};
  if (c.runs.empty()) return keys;
  for (const auto& [k, v] : c.runs.front().params.items()) {
    if (k == "predecessor") continue;  // an id, different along every continuation chain
    for (const auto& r : c.runs)
      if (!r.params.contains(k) || r.params[k] != v) {
        keys.insert(k);
        break;
      }
  }
  return keys;
}

nlohmann::json run_label(const std::set<std::string>& keys, const nlohmann::json& params) {
  nlohmann::json label = nlohmann::json::object();
  for (const auto& k : keys)
    if (params.contains(k)) label[k] = params[k];
  return label;
}

bool workers_wait_passively(int concurrent, int max_threads, unsigned cores, bool user_chose_policy) {
  if (user_chose_policy || max_threads <= 1) return false;
  return static_cast<long long>(concurrent) * max_threads > static_cast<long long>(cores);
}

std::vector<std::string> worker_environment(const char* const* base, bool passive) {
  std::vector<std::string> env;
  for (const char* const* e = base; e && *e; ++e) env.emplace_back(*e);
  if (passive) env.emplace_back("OMP_WAIT_POLICY=passive");
  return env;
}

namespace {
/// Cores this process may run on (its affinity mask: what a cgroup or taskset left it).
unsigned usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return static_cast<unsigned>(CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}
}  // namespace

std::vector<std::string> worker_arguments(const fs::path& binary, const fs::path& ws, double interval,
                                          const ExecuteOptions& o) {
  std::vector<std::string> a = {binary.string(), "worker", "--workspace", ws.string(), "--checkpoint-interval",
                                fmt::format("{}", interval)};
  if (o.retry_failed) a.push_back("--retry-failed");
  if (o.rerun_stale) a.push_back("--rerun-stale");
  return a;
}

int execute_local(const std::vector<Job>& jobs, const fs::path& ws, const ExecuteOptions& o) {
  const fs::path binary = o.jamflow_binary.empty() ? fs::read_symlink("/proc/self/exe") : o.jamflow_binary;
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = on_parent_signal;
  sigemptyset(&sa.sa_mask);
  parent_stop.store(0);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  const bool tty = ::isatty(STDERR_FILENO);
  std::deque<Job> pending(jobs.begin(), jobs.end());
  std::map<pid_t, Active> active;
  std::vector<Job> elsewhere;  // locked by another process: wait for it, then look again
  std::map<std::string, std::string> outcome;  // id -> done | failed | blocked
  std::size_t n_done = 0, n_failed = 0, n_blocked = 0;
  const auto t0 = Clock::now();
  auto next_display = t0, next_elsewhere_check = t0;
  bool forwarded = false;

  auto state_of = [&](const std::string& id) {
    if (auto it = outcome.find(id); it != outcome.end()) return it->second;
    for (const auto& j : pending) if (j.id == id) return std::string("pending");
    for (const auto& [pid, a] : active) if (a.job.id == id) return std::string("pending");
    for (const auto& j : elsewhere) if (j.id == id) return std::string("pending");
    return std::string(fs::exists(layout::run_dir(ws, id) / layout::summary) ? "done" : "blocked");
  };
  auto clear_line = [&] { if (tty) fmt::print(stderr, "\r\033[K"); };
  auto log = [&](const std::string& line) {
    clear_line();
    fmt::print(stderr, "{}\n", line);
  };
  const std::size_t total = jobs.size();

  int max_threads = 1;
  for (const Job& j : jobs) max_threads = std::max(max_threads, j.threads);
  const int concurrent = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, o.jobs)), total));
  const unsigned cores = usable_cores();
  const bool passive = workers_wait_passively(concurrent, max_threads, cores, std::getenv("OMP_WAIT_POLICY") != nullptr);
  if (passive)
    log(fmt::format("jamflow: {} run(s) at once of up to {} threads on {} core(s): the workers wait passively at "
                    "OpenMP barriers (OMP_WAIT_POLICY=passive; set OMP_WAIT_POLICY to choose otherwise)",
                    concurrent, max_threads, cores));
  const std::vector<std::string> environment = worker_environment(environ, passive);

  while (!pending.empty() || !active.empty() || !elsewhere.empty()) {
    if (const int sig = parent_stop.load(); sig && !forwarded) {
      // The terminal already sent SIGINT to the workers; a SIGTERM to this process alone
      // reaches them only through here. Either way each checkpoints and exits.
      for (const auto& [pid, a] : active) ::kill(pid, sig);
      forwarded = true;
      pending.clear();
      elsewhere.clear();
      log(fmt::format("jamflow: signal {}: checkpointing {} running run(s)", sig, active.size()));
    }
    // Start runs whose predecessor (if any) is done.
    while (!forwarded && static_cast<int>(active.size()) < o.jobs) {
      auto it = std::find_if(pending.begin(), pending.end(), [&](const Job& j) {
        if (j.predecessor.empty()) return true;
        const std::string s = state_of(j.predecessor);
        return s == "done" || s == "failed" || s == "blocked";
      });
      if (it == pending.end()) break;
      Job job = *it;
      pending.erase(it);
      if (!job.predecessor.empty() && state_of(job.predecessor) != "done") {
        outcome[job.id] = "blocked";
        ++n_blocked;
        log(fmt::format("jamflow: run {} blocked: its predecessor {} did not finish", job.id, job.predecessor));
        continue;
      }
      auto args = worker_arguments(binary, ws, job.checkpoint_interval_s, o);
      args.push_back(job.id);
      const pid_t pid = spawn(args, environment);
      if (pid < 0) {
        pending.push_front(job);
        break;
      }
      if (!tty) log(fmt::format("jamflow: run {} started ({})", job.id, describe(job.label)));
      active.emplace(pid, Active{job, Clock::now()});
    }
    // Reap finished workers; the run's files, not the exit code, say how it ended.
    int status = 0;
    pid_t pid;
    while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
      auto it = active.find(pid);
      if (it == active.end()) continue;
      Active a = it->second;
      active.erase(it);
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (code == exit_busy) {
        elsewhere.push_back(a.job);
        log(fmt::format("jamflow: run {} is running in another process; waiting for it", a.job.id));
        continue;
      }
      const double secs = std::chrono::duration<double>(Clock::now() - a.started).count();
      const RunInspection r = inspect_run(layout::run_dir(ws, a.job.id), sim::engine_version());
      if (r.state == RunState::done || r.state == RunState::stale) {
        outcome[a.job.id] = "done";
        ++n_done;
        log(fmt::format("jamflow: run {} done in {:.1f} s [{}/{}]", a.job.id, secs, n_done, total));
      } else if (r.state == RunState::failed) {
        outcome[a.job.id] = "failed";
        ++n_failed;
        log(fmt::format("jamflow: run {} FAILED: {}", a.job.id, r.reason));
      } else if (forwarded && (code == 130 || code == 143)) {
        log(fmt::format("jamflow: run {} interrupted{}", a.job.id,
                        r.has_checkpoint ? ", checkpoint written" : " before its first checkpoint"));
      } else {
        // Crashed or killed without writing a failure: counts as failed now, retried next time.
        outcome[a.job.id] = "failed";
        ++n_failed;
        log(fmt::format("jamflow: run {} ended without a result (worker exit code {}); it resumes next time",
                        a.job.id, code));
      }
    }
    const auto now = Clock::now();
    if (!forwarded && !elsewhere.empty() && now >= next_elsewhere_check) {
      next_elsewhere_check = now + std::chrono::milliseconds(500);
      for (auto it = elsewhere.begin(); it != elsewhere.end();) {
        const fs::path dir = layout::run_dir(ws, it->id);
        if (is_locked(dir / layout::lock)) {
          ++it;
          continue;
        }
        if (fs::exists(dir / layout::summary)) {
          outcome[it->id] = "done";
          ++n_done;
          log(fmt::format("jamflow: run {} done by another process [{}/{}]", it->id, n_done, total));
        } else {
          pending.push_front(*it);  // the other process stopped before finishing it: take over
        }
        it = elsewhere.erase(it);
      }
    }
    if (tty && now >= next_display) {
      next_display = now + std::chrono::seconds(1);
      double work = static_cast<double>(n_done + n_failed + n_blocked);
      std::string running;
      for (const auto& [p, a] : active) {
        double frac = 0;
        if (auto text = read_file(layout::run_dir(ws, a.job.id) / layout::progress)) {
          auto j = nlohmann::json::parse(*text, nullptr, false);
          if (j.is_object() && j.value("strain_target", 0.0) > 0) {
            frac = std::clamp(j.value("strain", 0.0) / j["strain_target"].get<double>(), 0.0, 1.0);
            running += fmt::format(" {}:{:.2f}/{:.2f}", a.job.id.substr(0, 6), j.value("strain", 0.0),
                                   j["strain_target"].get<double>());
          }
        }
        work += frac;
      }
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      const double eta = work > 0 ? elapsed * (static_cast<double>(total) - work) / work : -1;
      fmt::print(stderr, "\r\033[K[{}/{} done, {} running, {} failed] ETA {}{}", n_done, total, active.size(),
                 n_failed + n_blocked, format_duration(eta), running.substr(0, 100));
      std::fflush(stderr);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  clear_line();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (const int sig = parent_stop.load()) return 128 + sig;
  return n_failed + n_blocked > 0 ? 1 : 0;
}

}  // namespace jamflow::campaign
