// Engine throughput in particle-steps per second (issue 3, "Speed"): the sheared stage of a
// run exactly as run() drives it (collision tracking every step, virial and kinetic sums every
// sample_every = 10 steps, failure checks), τ_c* = 1.11e-3, for the cases on 1 and 2
// threads, printed as the Markdown table of the README. Each case is prepared once (preparation
// is not what is measured) and sheared to strain 2 before the clock starts (--pre-strain S;
// a default run samples after strain_equil = 2; until 2026-12-21 it was 2000 steps, strain 0.2,
// whose state, still in the transient, runs 6–18 % slower at N = 20000); every thread count
// starts from the same copy of that state.
//
//   build-sim/bench/bench_engine --whole-run          # the whole table (+ a whole run per case)
//   build-sim/bench/bench_engine --case bi2401 --threads 1 --particle-steps 2e7   # one row
//   build-sim/bench/bench_engine --case bi200000 --threads 1 --skin 0.3           # another skin
//
// Rates are given per CPU second (process CPU time of all threads: what the cores spent) and
// per wall second (what a user waits); on a shared machine only the first is reproducible
// under load, and the 2-thread speed-up is meaningful only when two cores are free.

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sim/engine.hpp"
#include "sim/failure_check.hpp"
#include "sim/integrator.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/preparation.hpp"
#include "sim/sampler.hpp"
#include "sim/step_team.hpp"

using namespace jamflow::sim;

namespace {

struct Case {
  const char* name;
  const char* label;
  int N;
  double phi, e;
  const char* dispersity;
};

const Case cases[] = {
    {"bi64", "bi N = 64, φ = 0.80, e = 0.9", 64, 0.80, 0.9, "bi"},
    {"bi256", "bi N = 256, φ = 0.80, e = 0.9", 256, 0.80, 0.9, "bi"},
    {"bi512", "bi N = 512, φ = 0.80, e = 0.9", 512, 0.80, 0.9, "bi"},
    {"bi2401", "bi N = 2401, φ = 0.80, e = 0.9", 2401, 0.80, 0.9, "bi"},
    {"bi2401m", "bi N = 2401, φ = 0.82, e = 0.9", 2401, 0.82, 0.9, "bi"},
    {"bi2401d", "bi N = 2401, φ = 0.84, e = 0.9", 2401, 0.84, 0.9, "bi"},
    {"bi2401j", "bi N = 2401, φ = 0.86, e = 0.9", 2401, 0.86, 0.9, "bi"},
    {"bi2401x", "bi N = 2401, φ = 0.90, e = 0.9", 2401, 0.90, 0.9, "bi"},
    {"mono2401", "mono N = 2401, φ = 0.50, e = 0.99", 2401, 0.50, 0.99, "mono"},
    {"bi20000", "bi N = 20000, φ = 0.80, e = 0.9", 20000, 0.80, 0.9, "bi"},
    {"bi200000", "bi N = 200000, φ = 0.80, e = 0.9", 200000, 0.80, 0.9, "bi"},
};

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string a;
  f >> a;
  return a;
}

/// The host's state for two threads, measured beside the rates: the round trip of one cache
/// line bounced between the first two CPUs this process may use (two threads pinned there,
/// up to 2·10⁵ bounces or 0.5 s, whichever comes first: a CPU quota below two cores must not
/// turn two spinning threads into a hang). On this VM it is ~350 ns in the spells where two
/// threads reach ~1.7× one and ~110 ns where they reach ~1.95×: every barrier and every line of
/// the other thread's boundary rows pays a share of it (README "Two threads, phase by phase").
/// "n/a" with fewer than two CPUs.
std::string core_round_trip() {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0 || CPU_COUNT(&allowed) < 2) return "n/a";
  int cpu[2], found = 0;
  for (int c = 0; c < CPU_SETSIZE && found < 2; ++c)
    if (CPU_ISSET(c, &allowed)) cpu[found++] = c;
  auto pin = [](int c) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(c, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
  };
  constexpr int most_bounces = 200000, stop = -1;
  alignas(128) std::atomic<int> line{0};
  int bounces = 0;
  double seconds = 0;
  std::thread main_side([&] {
    pin(cpu[0]);
    const auto t0 = std::chrono::steady_clock::now();
    const auto deadline = t0 + std::chrono::milliseconds(500);
    for (; bounces < most_bounces; ++bounces) {
      if (bounces % 64 == 0 && std::chrono::steady_clock::now() > deadline) break;
      line.store(2 * bounces + 1, std::memory_order_release);
      while (line.load(std::memory_order_acquire) != 2 * bounces + 2) {
      }
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    line.store(stop, std::memory_order_release);
  });
  std::thread other_side([&] {
    pin(cpu[1]);
    for (int k = 0;; ++k) {
      int seen;
      while ((seen = line.load(std::memory_order_acquire)) != 2 * k + 1 && seen != stop) {
      }
      if (seen == stop) return;
      line.store(2 * k + 2, std::memory_order_release);
    }
  });
  main_side.join(), other_side.join();
  if (bounces == 0) return "n/a";
  char out[80];
  std::snprintf(out, sizeof out, "%.0f ns (CPUs %d and %d, %d bounces)", seconds / bounces * 1e9, cpu[0], cpu[1], bounces);
  return out;
}


/// Heap bytes a run holds: the state (per-particle arrays, the list) and the build scratch kept
/// between builds.
std::size_t state_bytes(const State& s) {
  std::size_t b = 0;
  for (const auto* v : {&s.xy, &s.vx, &s.vy, &s.fx, &s.fy, &s.diameter, &s.ux, &s.uy})
    b += heap_bytes(*v);
  b += heap_bytes(s.id) + heap_bytes(s.list.xy_byte_i) + heap_bytes(s.list.xy_byte_j) +
       heap_bytes(s.list.in_contact) + heap_bytes(s.list.image) + heap_bytes(s.list.range2) + heap_bytes(s.list.incoming) +
       heap_bytes(s.list.own) + kept_build_scratch_bytes();
  return b;
}

/// --skin (the engine's default 0.2 unless given): the Verlet skin of every case.
double skin = 0.2;
double pre_strain = 2.0;  // strain sheared before the clock starts
bool equal_stripes = false;  // --equal-split: threads keep N/T particles each (no balancing)

Parameters params(const Case& c, int threads) {
  return parameters_from_json({{"N", c.N}, {"phi", c.phi}, {"e", c.e}, {"dispersity", c.dispersity},
                               {"tau_c", 1.11e-3}, {"threads", threads}, {"skin", skin}});
}

struct Row {
  double cpu_rate, wall_rate, pairs, steps_per_build, Z, bytes_per_particle;
};

/// `steps` sheared steps as run() takes them in the sampling stage.
[[gnu::noinline]] Row timed_sheared_steps(State s, const Parameters& p, long long steps) {
  const Derived d = derive(p);
  const SpringDashpot law{d.zeta};
  s.threads = p.threads;
  s.balance_threads = !equal_stripes;
  Sampler sampler(MeasureFlags::from(p.measure));
  const long long builds0 = s.list.builds;
  double Zsum = 0;
  long long nZ = 0;
  const double c0 = cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  with_team(p.threads, [&] {  // as run() does: one team for all the steps
    for (long long k = 1; k <= steps; ++k) {
      const bool sample = k % p.sample_every == 0;
      // As run() does: the second half kick left to the next step unless the velocities are read.
      EndChecks checks;
      checks.kinetics = sampler.needs_kinetics();
      const PairSums sums = velocity_verlet_step(s, law, p.dt, sample, true,
                                                 sample ? StepEnd::velocities : StepEnd::kick_pending, &checks);
      sampler.new_contacts += sums.new_contacts;
      if (sums.worst_overlap > max_overlap_ratio) std::fprintf(stderr, "overlap failure at step %lld\n", k);
      if (sample) {
        if (checks.non_finite) std::fprintf(stderr, "non-finite state at step %lld\n", k);
        sampler.sample(s, sums, p.dt * p.sample_every, &checks.peculiar);
        Zsum += 2.0 * static_cast<double>(sums.contacts) / s.N, ++nZ;
      }
    }
  });
  complete_kick(s);
  if (p.threads > 1 && s.list.split.size() == static_cast<std::size_t>(p.threads) + 1) {
    std::fprintf(stderr, "particles per thread at the end (%s):", equal_stripes ? "equal split" : "balanced");
    for (int t = 0; t < p.threads; ++t) std::fprintf(stderr, " %d", s.list.split[t + 1] - s.list.split[t]);
    std::fprintf(stderr, "\n");
  }
  const double cpu = cpu_seconds() - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double ps = static_cast<double>(steps) * s.N;
  return {ps / cpu, ps / wall, static_cast<double>(s.list.size()) / s.N,
          static_cast<double>(steps) / static_cast<double>(std::max<long long>(1, s.list.builds - builds0)),
          nZ ? Zsum / static_cast<double>(nZ) : 0.0, static_cast<double>(state_bytes(s)) / s.N};
}

/// The state as a LAMMPS data file (atom_style sphere, triclinic box whose tilt is the
/// Lees–Edwards offset, brought into (−L/2, L/2]), plus FILE.vars with the shell variables
/// bench/lammps/side_by_side.sh passes to lmp: gamma_n = 2ζ and erate = γ̇.
void write_lammps(const State& s, const Derived& d, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  const double tilt = s.offset > 0.5 * s.L ? s.offset - s.L : s.offset;
  std::fprintf(f, "jamflow bench_engine state\n\n%d atoms\n1 atom types\n\n", s.N);
  std::fprintf(f, "0 %.17g xlo xhi\n%.17g %.17g ylo yhi\n-0.5 0.5 zlo zhi\n%.17g 0 0 xy xz yz\n\n", s.L,
               -0.5 * s.L, 0.5 * s.L, tilt);
  std::fprintf(f, "Atoms # sphere\n\n");
  for (int k = 0; k < s.N; ++k) {
    const BoxedParticle q = boxed(s, k);
    std::fprintf(f, "%d 1 %.17g 1 %.17g %.17g 0\n", k + 1, s.diameter[k], q.x, q.y);
  }
  std::fprintf(f, "\nVelocities\n\n");
  for (int k = 0; k < s.N; ++k) std::fprintf(f, "%d %.17g %.17g 0 0 0 0\n", k + 1, boxed(s, k).vx, s.vy[k]);
  std::fclose(f);
  std::ofstream vars(path + ".vars");
  vars.precision(17);
  vars << "gamma_n=" << 2 * d.zeta << "\nerate=" << d.gamma_dot << "\n";
}

std::vector<int> parse_list(const char* a) {
  std::vector<int> out;
  for (const char* p = a; *p;) {
    out.push_back(std::atoi(p));
    while (*p && *p != ',') ++p;
    if (*p) ++p;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::vector<int> threads = {1, 2};
  double particle_steps = 4e8;  // ~3 s per row at the target rate
  std::string lammps;           // --write-lammps FILE: the prepared state of the (one) case
  bool whole = false;           // --whole-run: add a whole run of each case
  for (int a = 1; a < argc; ++a) {
    const bool more = a + 1 < argc;
    if (!std::strcmp(argv[a], "--case") && more) names.push_back(argv[++a]);
    else if (!std::strcmp(argv[a], "--threads") && more) threads = parse_list(argv[++a]);
    else if (!std::strcmp(argv[a], "--particle-steps") && more) particle_steps = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--write-lammps") && more) lammps = argv[++a];
    else if (!std::strcmp(argv[a], "--whole-run")) whole = true;
    else if (!std::strcmp(argv[a], "--skin") && more) skin = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--pre-strain") && more) pre_strain = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--equal-split")) equal_stripes = true;
    else {
      std::fprintf(stderr, "usage: bench_engine [--case NAME]... [--threads 1,2] [--particle-steps 4e8] [--write-lammps FILE] [--whole-run] [--skin 0.2] [--pre-strain 2] [--equal-split]\n"
                           "cases: bi64 bi256 bi512 bi2401 bi2401m bi2401d bi2401j bi2401x mono2401 bi20000 bi200000\n");
      return 2;
    }
  }
  const bool threaded = std::any_of(threads.begin(), threads.end(), [](int t) { return t > 1; });
  std::printf("load average at start: %s\n", loadavg().c_str());
  if (threaded) std::printf("cache-line round trip between two cores at start: %s\n", core_round_trip().c_str());
  std::printf("\n");
  std::printf("| case | threads | particle-steps/s (CPU) | particle-steps/s (wall) | speed-up (wall) | "
              "pairs/particle | steps/build | Z | bytes/particle |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    if (!names.empty() && std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    const Parameters p1 = params(c, 1);
    const Derived d = derive(p1);
    long long prep_steps = 0;
    State s = prepare_state(p1, d, auto_initial_temperature(p1, d), prep_steps);
    const SpringDashpot law{d.zeta};
    initial_forces(s, law, true);
    const long long pre_steps = std::llround(pre_strain / (d.gamma_dot * p1.dt));
    for (long long k = 0; k < pre_steps; ++k) velocity_verlet_step(s, law, p1.dt, false, true);  // leave the start
    if (!lammps.empty()) write_lammps(s, d, lammps);
    const long long steps = std::max<long long>(200, static_cast<long long>(particle_steps / c.N));
    double wall1 = 0;
    for (int t : threads) {
      const Row r = timed_sheared_steps(s, params(c, t), steps);
      if (t == 1) wall1 = r.wall_rate;
      char speedup[32] = "";
      if (t != 1 && wall1 > 0) std::snprintf(speedup, sizeof speedup, "%.2f", r.wall_rate / wall1);
      std::printf("| %s | %d | %.3g | %.3g | %s | %.2f | %.0f | %.2f | %.0f |\n", c.label, t, r.cpu_rate, r.wall_rate,
                  speedup, r.pairs, r.steps_per_build, r.Z, r.bytes_per_particle);
      std::fflush(stdout);
    }
    if (whole) {
      // One whole run as `jamflow sim` does it (preparation, transient and sampling, strain
      // 1 + 2) on the first thread count: its particle_steps_per_s (N × every integration
      // step, preparation included, per wall second) and the same per CPU second.
      Parameters p = params(c, threads.front());
      p.strain_equil = 1.0, p.strain_sample = 2.0;
      const nlohmann::json summary = run(p).summary;
      const double rate = summary["particle_steps_per_s"].get<double>();
      const double cpu_rate = rate * summary["wall_s"].get<double>() / summary["cpu_s"].get<double>();
      std::printf("| whole run %s, strain 1 + 2, preparation incl. | %d | %.3g | %.3g | | | | | |\n", c.label, p.threads,
                  cpu_rate, rate);
      std::fflush(stdout);
    }
  }
  std::printf("\nload average at end: %s\n", loadavg().c_str());
  if (threaded) std::printf("cache-line round trip between two cores at end: %s\n", core_round_trip().c_str());
}
