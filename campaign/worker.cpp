// `jamflow worker`: executes runs of a workspace in this process. Local parallel runs and SLURM
// array tasks both come through here, so a run is always executed by the same code under the
// same lock, and a SIGKILL of one run's process never touches another run.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "campaign/atomic_file.hpp"
#include "campaign/index_changes.hpp"
#include "campaign/campaign.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/run_state.hpp"
#include "campaign/workspace_layout.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;

namespace {

std::atomic<int> stop_signal{0};

extern "C" void on_stop_signal(int sig) { stop_signal.store(sig); }

enum class Outcome { done, skipped, failed, blocked, busy, interrupted };

void remove_files(const fs::path& dir, std::initializer_list<const char*> names) {
  std::error_code ec;
  for (const char* n : names) fs::remove(dir / n, ec);
}

/// Keeps a corrupt run's files for inspection instead of deleting them.
void set_aside(const fs::path& dir) {
  const auto stamp = std::chrono::system_clock::now().time_since_epoch() / std::chrono::seconds(1);
  const fs::path attic = dir / fmt::format("corrupt.{}", stamp);
  std::error_code ec;
  fs::create_directories(attic, ec);
  for (const char* n : {layout::summary, layout::result, layout::failure, layout::checkpoint, layout::checkpoint_prev})
    if (fs::exists(dir / n)) fs::rename(dir / n, attic / n, ec);
}

void write_failure(const fs::path& dir, nlohmann::json summary, const std::string& reason) {
  if (!summary.is_object()) summary = nlohmann::json::object();
  summary["status"] = "failed";
  summary["reason"] = reason;
  write_file_atomic(dir / layout::failure, summary.dump(2) + "\n");
}

/// Provenance: one entry per time a process started computing the run. An entry without an
/// outcome is an attempt that was killed.
class AttemptLog {
 public:
  AttemptLog(const fs::path& dir, bool resumed) : file_(dir / layout::attempts) {
    if (auto text = read_file(file_)) log_ = nlohmann::json::parse(*text, nullptr, false);
    if (!log_.is_array()) log_ = nlohmann::json::array();
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    log_.push_back({{"pid", ::getpid()}, {"host", host}, {"started", now()}, {"resumed", resumed}});
    write();
  }
  void finish(const std::string& outcome) {
    log_.back()["ended"] = now();
    log_.back()["outcome"] = outcome;
    write();
  }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }
  void write() { write_file_atomic(file_, log_.dump(1) + "\n"); }
  fs::path file_;
  nlohmann::json log_;
};

Outcome run_one(const fs::path& ws, const std::string& id, const WorkerOptions& o) {
  const fs::path dir = layout::run_dir(ws, id);
  if (!fs::exists(dir / layout::params)) {
    fmt::print(stderr, "jamflow worker: {}: no such run (no {})\n", id, (dir / layout::params).string());
    return Outcome::failed;
  }
  auto lock = RunLock::try_acquire(dir / layout::lock);
  if (!lock) return Outcome::busy;
  const std::string engine = sim::engine_version();
  RunInspection insp = inspect_run(dir, engine);
  switch (insp.state) {
    case RunState::done: return Outcome::skipped;
    case RunState::stale:
      if (!o.rerun_stale) return Outcome::skipped;
      remove_files(dir, {layout::summary, layout::result, layout::failure, layout::checkpoint, layout::checkpoint_prev});
      mark_changed(ws, id);  // the index says stale: not any more
      break;
    case RunState::corrupt:
      if (!o.retry_failed || insp.params.is_null()) return insp.params.is_null() ? Outcome::failed : Outcome::skipped;
      set_aside(dir);
      mark_changed(ws, id);
      break;
    case RunState::failed:
      if (!o.retry_failed) return Outcome::skipped;
      // A failure is deterministic given the checkpoint: a retry starts from scratch.
      remove_files(dir, {layout::failure, layout::checkpoint, layout::checkpoint_prev});
      mark_changed(ws, id);
      break;
    case RunState::planned:
    case RunState::running: break;
  }

  sim::Parameters params;
  try {
    params = sim::parameters_from_json(insp.params);
  } catch (const std::exception& e) {
    write_failure(dir, nullptr, fmt::format("params.json rejected by the engine: {}", e.what()));
    return Outcome::failed;
  }
  sim::RunOptions ro;
  ro.files.checkpoint = dir / layout::checkpoint;
  ro.files.checkpoint_prev = dir / layout::checkpoint_prev;
  ro.files.result = dir / layout::result;
  if (!params.predecessor.empty()) {
    const fs::path pred = layout::run_dir(ws, params.predecessor);
    if (!fs::exists(pred / layout::summary)) return Outcome::blocked;
    ro.files.initial_state = pred / layout::result;
  }
  // Checkpoints of another engine version cannot continue bit-exactly: start over.
  if (!insp.engine.empty() && insp.engine != engine)
    remove_files(dir, {layout::checkpoint, layout::checkpoint_prev});
  write_file_atomic(dir / layout::engine, engine_record().dump(2) + "\n");

  ro.checkpoint_interval_s = o.checkpoint_interval_s;
  ro.stop_signal = &stop_signal;
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  ro.on_progress = [&](const sim::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(900)) return;
    last = now;
    try {
      write_file_atomic(dir / layout::progress,
                        nlohmann::json{{"stage", p.stage},
                                       {"step", p.step},
                                       {"strain", p.strain},
                                       {"strain_target", p.strain_target},
                                       {"particle_steps_per_s", p.particle_steps_per_s},
                                       {"pid", ::getpid()}}
                            .dump());
    } catch (const std::exception&) {
      // Progress is a display aid; a full disk shows up when the checkpoint is written.
    }
  };

  AttemptLog attempt(dir, fs::exists(ro.files.checkpoint) || fs::exists(ro.files.checkpoint_prev));
  sim::RunOutcome out;
  try {
    out = sim::run(params, ro);
  } catch (const std::exception& e) {
    remove_files(dir, {layout::progress});
    attempt.finish("failed");
    write_failure(dir, nullptr, fmt::format("engine error: {}", e.what()));
    return Outcome::failed;
  }
  remove_files(dir, {layout::progress});
  switch (out.status) {
    case sim::RunStatus::done:
      // The summary first: it is what makes the run done. A kill between the two writes then
      // leaves a done run whose last attempt has no outcome, never an attempt marked done
      // without a summary (which the next `run` would compute again from the checkpoint).
      write_file_atomic(dir / layout::summary, out.summary.dump(2) + "\n");
      attempt.finish("done");
      // The result holds the final state; the checkpoints are no longer needed.
      remove_files(dir, {layout::checkpoint, layout::checkpoint_prev});
      return Outcome::done;
    case sim::RunStatus::failed: {
      attempt.finish("failed");
      std::string reason = "failed";
      if (out.summary.contains("failure")) reason = "failure: " + out.summary["failure"].dump();
      write_failure(dir, out.summary, reason);
      return Outcome::failed;
    }
    case sim::RunStatus::interrupted: attempt.finish("interrupted"); return Outcome::interrupted;
  }
  return Outcome::failed;
}

std::vector<std::string> task_ids(const WorkerOptions& o) {
  std::vector<std::string> ids = o.run_ids;
  if (o.task_list.empty()) return ids;
  std::ifstream in(o.task_list);
  std::string line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i != o.task_index) continue;
    std::istringstream words(line);
    for (std::string w; words >> w;) ids.push_back(w);
  }
  return ids;
}

}  // namespace

int run_worker(const WorkerOptions& o) {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const auto ids = task_ids(o);
  if (ids.empty()) {
    fmt::print(stderr, "jamflow worker: no runs given (task {} of {})\n", o.task_index, o.task_list.string());
    return 2;
  }
  int code = 0;
  for (const auto& id : ids) {
    if (stop_signal.load()) break;
    Outcome r;
    try {
      r = run_one(o.workspace, id, o);
    } catch (const std::exception& e) {
      fmt::print(stderr, "jamflow worker: run {}: {}\n", id, e.what());
      r = Outcome::failed;
    }
    // After the run's files changed (done, failed, checkpointed), so that `status` looks at it
    // again even where its fresh index says final (index_changes.hpp).
    if (r != Outcome::skipped && r != Outcome::busy) mark_changed(o.workspace, id);
    if (r == Outcome::interrupted) break;
    if (r == Outcome::failed || r == Outcome::blocked) code = 1;
    if (r == Outcome::busy && code == 0) code = 75;
  }
  if (const int sig = stop_signal.load()) return 128 + sig;
  return code;
}

}  // namespace jamflow::campaign
