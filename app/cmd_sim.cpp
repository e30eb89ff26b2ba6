// `jamflow sim [PARAMS.json] [--set key=value ...] [--out DIR]` (DESIGN.md §6): one run in the
// foreground, its summary JSON on stdout, progress on stderr only when that is a terminal.

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "campaign/atomic_file.hpp"
#include "commands.hpp"
#include "sim/engine.hpp"

namespace jamflow::app {
namespace {

std::atomic<int> stop_signal{0};
extern "C" void on_signal(int sig) { stop_signal.store(sig); }

/// "--set key=value": the value is JSON when it parses as JSON (numbers, arrays, "auto" as a
/// quoted string), otherwise the bare word as a string (dispersity=mono).
bool apply_set(nlohmann::json& j, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) {
    fmt::print(stderr, "jamflow sim: --set {}: expected key=value\n", kv);
    return false;
  }
  const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
  auto parsed = nlohmann::json::parse(text, nullptr, false);
  j[key] = parsed.is_discarded() ? nlohmann::json(text) : parsed;
  return true;
}

}  // namespace

int cmd_sim(const SimOptions& o) {
  nlohmann::json j = nlohmann::json::object();
  if (!o.params_file.empty()) {
    std::ifstream in(o.params_file);
    if (!in) {
      fmt::print(stderr, "jamflow sim: cannot read {}\n", o.params_file);
      return 2;
    }
    j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      fmt::print(stderr, "jamflow sim: {}: not a JSON object of parameter keys\n", o.params_file);
      return 2;
    }
  }
  for (const auto& kv : o.sets)
    if (!apply_set(j, kv)) return 2;

  sim::Parameters p;
  try {
    p = sim::parameters_from_json(j);
  } catch (const sim::ParameterError& e) {
    fmt::print(stderr, "jamflow sim: bad parameter{}: {}\n", o.params_file.empty() ? "" : " in " + o.params_file,
               e.what());
    return 2;
  }

  // A note, not an error: two threads were slower than one below ~200 particles per thread
  // on the 2-core VM measured (README "Threads and --jobs": whole runs at φ = 0.80 with the
  // run's own team, step_team.hpp: 0.87× at N = 256, 1.05–1.14× at 512, 1.40× at 1024).
  constexpr int particles_per_thread_repaid = 200;
  if (p.threads > 1 && p.N < particles_per_thread_repaid * p.threads)
    fmt::print(stderr,
               "jamflow sim: note: threads = {} at N = {}: below ~{} particles per thread one thread was faster "
               "where measured (README \"Threads and --jobs\"); the results do not depend on threads\n",
               p.threads, p.N, particles_per_thread_repaid);

  sim::RunOptions ro;
  if (!o.out_dir.empty()) {
    const std::filesystem::path dir(o.out_dir);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      fmt::print(stderr, "jamflow sim: --out {}: {}\n", o.out_dir, ec.message());
      return 2;
    }
    ro.files.checkpoint = dir / "checkpoint.h5";
    ro.files.checkpoint_prev = dir / "checkpoint.prev.h5";
    ro.files.result = dir / "result.h5";
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ro.stop_signal = &stop_signal;
  if (isatty(STDERR_FILENO)) {
    ro.on_progress = [](const sim::Progress& pr) {
      fmt::print(stderr, "\r{:<11} step {:>10}  strain {:8.3f} / {:.3f}  {:.3g} particle-steps/s ", pr.stage,
                 pr.step, pr.strain, pr.strain_target, pr.particle_steps_per_s);
      std::fflush(stderr);
    };
  }

  sim::RunOutcome out;
  try {
    out = sim::run(p, ro);
  } catch (const std::exception& e) {
    fmt::print(stderr, "\njamflow sim: run failed: {}\n", e.what());
    return 1;
  }
  if (ro.on_progress) fmt::print(stderr, "\n");
  if (out.status == sim::RunStatus::interrupted) {
    const int sig = stop_signal.load();
    // Interrupted during the preparation (seconds) there is no checkpoint: the next run
    // prepares again from the seed, bit-identically.
    const bool saved = !o.out_dir.empty() && std::filesystem::exists(ro.files.checkpoint);
    fmt::print(stderr, "jamflow sim: interrupted by signal {}{}\n", sig,
               saved ? fmt::format("; checkpoint in {}", o.out_dir) : std::string("; no checkpoint written"));
    return 128 + sig;
  }
  const std::string text = out.summary.dump(2);
  if (!o.out_dir.empty()) {
    try {
      campaign::write_file_atomic(std::filesystem::path(o.out_dir) / "summary.json", text + "\n");
    } catch (const std::exception& e) {
      fmt::print(stderr, "jamflow sim: {}\n", e.what());
      return 1;
    }
  }
  std::cout << text << std::endl;
  if (out.status == sim::RunStatus::failed) {
    fmt::print(stderr, "jamflow sim: run failed: {}\n", out.summary["failure"].dump());
    return 1;
  }
  return 0;
}

}  // namespace jamflow::app
