// The run-time-against-error study of issue 7 (README "Run time against error"): runs every
// job of the plan through the embedded engine (jamflow::sim::run, no files), records each
// run's observables with their error bars and its cost (CPU seconds of the thread that ran it
// and particle-steps, because wall time on the shared machine is noise), then analyses them.
//
//   study --scale small|full --out DIR [--jobs 2] [--only GROUP] [--plan] [--analyse-only]
//
// --plan prints the estimated cost by group and state point (with --out, what is still to run).
// DIR/runs.csv is appended to as runs finish, and jobs already in it are skipped, so an
// interrupted study continues where it stopped.

#include <sys/resource.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "sim/engine.hpp"
#include "study_analysis.hpp"

using namespace jamflow;
using namespace jamflow::study;

namespace {

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

const char* header =
    "key,state,status,engine_version,cpu_s,wall_s,particle_steps,steps,strain_sampled,worst_rel_error";
// After the observables: the recorded observables whose error had no plateau
// (`<obs>_err_converged: false`), joined by ';' (engine revision 3 on; absent before).

std::string csv_line(const RunRecord& r) {
  std::ostringstream o;
  o.precision(10);
  o << r.key << ',' << r.state << ',' << r.status << ',' << r.engine_version << ',' << r.cpu_s << ',' << r.wall_s
    << ',' << r.particle_steps << ',' << r.steps << ',' << r.strain_sampled << ',' << r.worst_rel_error;
  for (const auto& name : recorded_observables) {
    auto it = r.obs.find(name);
    const Value v = it == r.obs.end() ? Value{NAN, NAN} : it->second;
    o << ',' << v.mean << ',' << v.err;
  }
  o << ',' << r.unconverged;
  return o.str();
}

std::map<std::string, RunRecord> read_runs(const std::filesystem::path& file) {
  std::map<std::string, RunRecord> runs;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    const std::size_t cells = 10 + 2 * recorded_observables.size();
    if (f.size() != cells && f.size() != cells + 1) continue;  // a line cut by a kill
    RunRecord r{f[0], f[1], f[2], f[3], std::stod(f[4]), std::stod(f[5]), std::stod(f[6]),
                std::stod(f[8]), std::stod(f[9]), std::stoll(f[7]), {}, {}};
    for (std::size_t k = 0; k < recorded_observables.size(); ++k)
      r.obs[recorded_observables[k]] = {std::stod(f[10 + 2 * k]), std::stod(f[11 + 2 * k])};
    if (f.size() > cells) r.unconverged = f[cells];
    runs[r.key] = r;
  }
  return runs;
}

/// The engine's adaptive stop rule (sim/sampler.cpp): the worst relative error among these.
double worst_relative_error(const RunRecord& r) {
  double worst = 0;
  for (const char* name : {"P_star", "eta_star", "T", "Z", "collision_rate"}) {
    auto it = r.obs.find(name);
    if (it == r.obs.end()) continue;
    worst = std::max(worst, std::abs(it->second.err / it->second.mean));
  }
  return worst;
}

RunRecord run_job(const Job& job) {
  const sim::Parameters p = sim::parameters_from_json(job.params);
  const double cpu0 = job.alone ? process_cpu_s() : thread_cpu_s();
  const sim::RunOutcome out = sim::run(p);
  const double cpu = (job.alone ? process_cpu_s() : thread_cpu_s()) - cpu0;
  const nlohmann::json& s = out.summary;
  RunRecord r;
  r.key = job.key;
  r.state = job.state;
  r.status = s.value("status", "interrupted");
  r.engine_version = s.value("engine_version", "");
  r.cpu_s = cpu;
  r.wall_s = s.value("wall_s", 0.0);
  // particle_steps_per_s × wall_s = N × all integration steps, the preparation included.
  r.particle_steps = s.value("particle_steps_per_s", 0.0) * r.wall_s;
  r.steps = s.value("steps", 0LL);
  r.strain_sampled = s.value("strain_sampled", 0.0);
  for (const auto& name : recorded_observables)
    if (s.contains(name)) {
      r.obs[name] = {s[name]["mean"].get<double>(), s[name]["err"].get<double>()};
      if (!s.value(name + "_err_converged", true)) r.unconverged += (r.unconverged.empty() ? "" : ";") + name;
    }
  r.worst_rel_error = worst_relative_error(r);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scale = "small", out_dir, only;
  int workers = 2;
  bool plan_only = false, analyse_only = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--scale" && a + 1 < argc) scale = argv[++a];
    else if (arg == "--out" && a + 1 < argc) out_dir = argv[++a];
    else if (arg == "--jobs" && a + 1 < argc) workers = std::max(1, std::atoi(argv[++a]));
    else if (arg == "--only" && a + 1 < argc) only = argv[++a];
    else if (arg == "--plan") plan_only = true;
    else if (arg == "--analyse-only") analyse_only = true;
    else {
      std::cerr << "usage: study --scale small|full --out DIR [--jobs 2] [--only GROUP] [--plan] [--analyse-only]\n";
      return 2;
    }
  }
  Plan plan, full;  // `full`: the whole plan, for the analysis of DIR (--only runs a part of it)
  try {
    plan = full = make_plan(scale);
    if (!only.empty()) {
      // One group's runs only (e.g. re-measuring the threads cost on a changed engine).
      std::set<std::string> keep;
      for (const Group& g : plan.groups)
        if (g.name == only) keep.insert(g.keys.begin(), g.keys.end());
      if (keep.empty()) throw std::invalid_argument("no group " + only);
      std::erase_if(plan.jobs, [&](const Job& j) { return !keep.count(j.key); });
    }
  } catch (const std::exception& ex) {
    std::cerr << "study: " << ex.what() << '\n';
    return 2;
  }
  double estimate = 0;
  for (const Job& j : plan.jobs) estimate += j.estimated_cpu_s;
  std::fprintf(stderr, "study --scale %s: %zu runs, estimated %.0f CPU s (%s)\n", scale.c_str(), plan.jobs.size(),
               estimate, sim::engine_version().c_str());
  if (plan_only) {
    // Cost by group and state point; a job shared by groups counts in the first that lists it.
    // With --out, also what is still to run there (jobs not yet in DIR/runs.csv).
    const auto cached = out_dir.empty() ? std::map<std::string, RunRecord>{}
                                        : read_runs(std::filesystem::path(out_dir) / "runs.csv");
    std::map<std::string, bool> counted;
    for (const Group& g : plan.groups) {
      std::map<std::string, std::pair<double, int>> by_state, todo;
      for (const std::string& key : g.keys)
        if (const Job* j = plan.find(key); j && !counted[key]) {
          counted[key] = true;
          by_state[j->state].first += j->estimated_cpu_s, ++by_state[j->state].second;
          if (!cached.count(key)) todo[j->state].first += j->estimated_cpu_s, ++todo[j->state].second;
        }
      for (const auto& [state, cpu] : by_state)
        if (out_dir.empty())
          std::fprintf(stderr, "  %-14s %-20s %7.0f CPU s\n", g.name.c_str(), state.c_str(), cpu.first);
        else
          std::fprintf(stderr, "  %-14s %-20s %7.0f CPU s, %3d runs; to run: %3d, %7.0f CPU s\n", g.name.c_str(),
                       state.c_str(), cpu.first, cpu.second, todo[state].second, todo[state].first);
    }
    return 0;
  }
  if (out_dir.empty()) {
    std::cerr << "study: --out DIR is required\n";
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path runs_csv = std::filesystem::path(out_dir) / "runs.csv";
  const std::map<std::string, RunRecord> runs = read_runs(runs_csv);

  if (!analyse_only) {
    std::vector<const Job*> todo, alone;
    for (const Job& j : plan.jobs)
      if (!runs.count(j.key)) (j.alone ? alone : todo).push_back(&j);
    const bool fresh = !std::filesystem::exists(runs_csv);
    // A study killed while appending leaves a cut last line without its newline: end it, so
    // the next record starts a line of its own (read_runs skips the cut one, and its job is run
    // again once) instead of being glued to it and lost on every later read.
    bool cut = false;
    if (!fresh && std::filesystem::file_size(runs_csv) > 0) {
      std::ifstream in(runs_csv, std::ios::binary);
      in.seekg(-1, std::ios::end);
      cut = in.get() != '\n';
    }
    std::ofstream csv(runs_csv, std::ios::app);
    if (cut) csv << '\n' << std::flush;
    if (fresh) {
      csv << header;
      for (const auto& name : recorded_observables) csv << ',' << name << ',' << name << "_err";
      csv << ",unconverged\n" << std::flush;
    }
    std::mutex mutex;
    std::atomic<std::size_t> next{0};
    std::size_t done = 0;
    const double total = static_cast<double>(todo.size() + alone.size());
    auto record = [&](const RunRecord& r) {
      std::lock_guard lock(mutex);
      csv << csv_line(r) << '\n' << std::flush;
      std::fprintf(stderr, "[%3.0f%%] %s %s %s cpu %.1f s\n", 100.0 * ++done / total, r.key.c_str(),
                   r.state.c_str(), r.status.c_str(), r.cpu_s);
    };
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
      pool.emplace_back([&] {
        for (std::size_t k; (k = next++) < todo.size();) record(run_job(*todo[k]));
      });
    for (auto& t : pool) t.join();
    // Multi-threaded runs alone: their process CPU time is then theirs only.
    for (const Job* j : alone) record(run_job(*j));
  }
  // The whole plan's analysis of everything in runs.csv, so --only GROUP does not leave tables.md
  // and knobs.csv with that group alone. Read back from the file, not from the runs in memory
  // (full precision): the tables of a fresh study are then those any later --analyse-only writes.
  analyse(full, read_runs(runs_csv), out_dir);
  return 0;
}
