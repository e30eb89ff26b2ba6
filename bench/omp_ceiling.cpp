// What two threads can gain on this machine at the engine's granularity, without the engine:
// one OpenMP parallel region per "step" (as velocity_verlet_step opens one), each thread
// working on its half of the data and meeting at one barrier, for three kinds of work —
// nothing (the fork, barrier and join alone), a streaming update of arrays of the size of a
// step's per-particle data, and arithmetic on data that stays in L1. The speed-up of two
// threads over one at a step time of ~100 µs is the ceiling the engine's 2-thread speed-up at
// N = 20000 can be read against (README "Speed"); on a VM it is a property of the host.
//
//   build-sim/bench/omp_ceiling            # the table
//   build-sim/bench/omp_ceiling --reps 20000

#include <omp.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fmt/core.h>

namespace {

/// Seconds per region of `reps` regions on `threads` threads; each thread updates its half of
/// `data` `sweeps` times (a multiply-add per element and a sum, so no pass is optimised away).
double seconds_per_region(int threads, std::vector<double>& data, int sweeps, int reps) {
  const std::size_t n = data.size();
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
      double* a = data.data();
      for (int w = 0; w < sweeps; ++w)
        for (std::size_t k = n * t / T; k < n * (t + 1) / T; ++k) {
          a[k] = a[k] * 0.999 + 0.001;
          sink += a[k];
        }
#pragma omp barrier
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (sink == 42.0) fmt::print(" ");  // keeps the sum alive
  return s / reps;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 5000;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--reps") == 0 && a + 1 < argc) {
      reps = std::atoi(argv[++a]);
    } else {
      fmt::print(stderr, "usage: omp_ceiling [--reps N]\n");
      return 2;
    }
  }
  struct Kind {
    const char* what;
    std::size_t doubles;
    int sweeps;
  };
  // 400 000 doubles = 3.2 MB: about what a step of N = 20000 streams through (~140 B/particle).
  const Kind kinds[] = {{"empty region (fork, barrier, join)", 2, 0},
                        {"streaming, 3.2 MB per region", 400000, 1},
                        {"streaming, 0.8 MB per region", 100000, 1},
                        {"arithmetic on 160 kB, 20 sweeps", 20000, 20},
                        {"arithmetic on 160 kB, 200 sweeps", 20000, 200}};
  fmt::print("| work per region | 1 thread (µs) | 2 threads (µs) | speed-up |\n|---|---|---|---|\n");
  for (const Kind& k : kinds) {
    std::vector<double> data(k.doubles, 1.0);
    const int r = k.sweeps >= 200 ? std::max(1, reps / 20) : reps;
    seconds_per_region(2, data, k.sweeps, r / 10 + 1);  // warm up the team and the caches
    const double one = seconds_per_region(1, data, k.sweeps, r);
    const double two = seconds_per_region(2, data, k.sweeps, r);
    fmt::print("| {} | {:.2f} | {:.2f} | {:.2f} |\n", k.what, 1e6 * one, 1e6 * two, one / two);
  }
}
