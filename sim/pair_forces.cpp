// Forces over the list: the dispatch to the pair loop of sim/pair_loop.hpp (baseline or AVX
// build of the same code), the threads' pair ranges (owner computes) and the public entry point.

#include "sim/pair_forces.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/integrator.hpp"

#define JAMFLOW_PAIR_LOOP_NS pair_loop_base
#include "sim/pair_loop.hpp"
#include "sim/step_team.hpp"
#undef JAMFLOW_PAIR_LOOP_NS

namespace jamflow::sim {
#ifdef JAMFLOW_AVX_CLONES
namespace pair_loop_avx {
PairSums list_pairs(State& s, const PairStep& ps, std::size_t begin, std::size_t end, const OwnedRange* owned);
}
#endif

namespace {
/// The pair loop of this CPU: interior pairs [begin, end) and the image pairs, forces on
/// `owned` particles only, or on all (nullptr).
PairSums dispatch(State& s, const PairStep& ps, std::size_t begin, std::size_t end, const OwnedRange* owned) {
#ifdef JAMFLOW_AVX_CLONES
  static const bool avx = __builtin_cpu_supports("avx");
  if (avx) return pair_loop_avx::list_pairs(s, ps, begin, end, owned);
#endif
  return pair_loop_base::list_pairs(s, ps, begin, end, owned);
}
}  // namespace

PairStep pair_step(const State& s, double offset, long long wraps, std::uint8_t stamp, double zeta, bool virial,
                   bool track) {
  return {ImageTable(s.L, offset + static_cast<double>(wraps) * s.L, s.gamma_dot), zeta, stamp, virial, track};
}

PairStep pair_step(const State& s, double zeta, bool virial, bool track) {
  return pair_step(s, s.offset, s.list.offset_wraps, s.list.contact_stamp, zeta, virial, track);
}

double* kept_segment_virial(int n) {
  static thread_local std::vector<double> segments;
  segments.resize(2 * virial_segments(n));
  return segments.data();
}

void fold_segment_virial(const double* segment_virial, int n, PairSums& sums) {
  double trace = 0, xy = 0;
  for (std::size_t g = 0, end = virial_segments(n); g < end; ++g) {
    trace += segment_virial[2 * g];
    xy += segment_virial[2 * g + 1];
  }
  sums.virial_trace = trace;
  sums.virial_xy = xy;
}

PairSums pair_forces_all(State& s, const PairStep& ps) {
  if (!ps.virial) return dispatch(s, ps, 0, s.list.interior, nullptr);
  PairStep with_segments = ps;
  with_segments.segment_virial = kept_segment_virial(s.N);
  std::fill_n(with_segments.segment_virial, 2 * virial_segments(s.N), 0.0);
  PairSums sums = dispatch(s, with_segments, 0, s.list.interior, nullptr);
  fold_segment_virial(with_segments.segment_virial, s.N, sums);
  return sums;
}

PairSums pair_forces_owned(State& s, const PairStep& ps, int t) {
  const NeighbourList& list = s.list;
  const auto [lo, hi] = thread_particles(s, t);
  if (hi == lo) return {};  // (more threads than segments)
  if (ps.virial) {  // its own segments: split points lie on segment boundaries
    const std::size_t first = static_cast<std::size_t>(lo) >> virial_segment_shift;
    std::fill(ps.segment_virial + 2 * first, ps.segment_virial + 2 * virial_segments(hi), 0.0);
  }
  const OwnedRange owned{static_cast<std::uint32_t>(lo), static_cast<std::uint32_t>(hi - lo)};
  return dispatch(s, ps, list.incoming[t], list.own[t + 1], &owned);
}

bool thread_pairs_current(const State& s, int threads) {
  return s.list.ranges_threads == threads && s.list.ranges_build == s.list.builds &&
         s.list.own.size() == static_cast<std::size_t>(threads) + 1;
}

void assign_thread_pairs(State& s, int threads) {
  NeighbourList& list = s.list;
  // A split must cut on segment boundaries (each thread's virial segments its own alone).
  bool usable = list.split.size() == static_cast<std::size_t>(threads) + 1 && list.split.front() == 0 &&
                list.split.back() == s.N;
  for (std::size_t t = 1; usable && t < list.split.size(); ++t)
    usable = list.split[t] >= list.split[t - 1] && (list.split[t] % virial_segment == 0 || list.split[t] == s.N);
  if (!usable) list.split = equal_split(s.N, threads);
  const std::size_t interior = list.interior;
  // The interior segment is sorted by i (builds scan i in order), and j > i there.
  list.own.resize(threads + 1);
  for (int t = 0; t <= threads; ++t) list.own[t] = list.first_pair_from(0, interior, list.split[t]);
  list.incoming.assign(list.own.begin(), list.own.end() - 1);
  // The thread of each pair's j, where it is a later one than i's: that thread must start there.
  // (The last u with split[u] ≤ p: threads owning nothing are passed over.)
  auto thread_of = [&](std::int32_t p) {
    return static_cast<int>(std::upper_bound(list.split.begin(), list.split.end(), p) - list.split.begin()) - 1;
  };
  for (int t = 0; t + 1 < threads; ++t) {
    const std::int32_t hi = list.split[t + 1];
    for (std::size_t k = list.own[t]; k < list.own[t + 1]; ++k)
      if (list.j(k) >= hi) {
        const int u = thread_of(list.j(k));
        list.incoming[u] = std::min(list.incoming[u], k);
      }
  }
  list.ranges_threads = threads;
  list.ranges_build = list.builds;
}

PairSums compute_pair_forces(State& s, const SpringDashpot& law, bool virial, bool track, PairPass pass) {
  complete_kick(s);  // the forces are overwritten: a pending kick must have used them
  if (track) s.list.begin_tracked_evaluation();
  PairStep ps = pair_step(s, law.zeta, virial, track);
  ps.pass = pass;
  const int threads = std::max(1, s.threads);
  if (threads == 1) {
    std::fill(s.fx.begin(), s.fx.end(), 0.0);
    std::fill(s.fy.begin(), s.fy.end(), 0.0);
    return pair_forces_all(s, ps);
  }
  if (!thread_pairs_current(s, threads)) assign_thread_pairs(s, threads);
  // Each thread zeroes and fills only its own particles' forces: no buffers, no reduction, and
  // the forces are the serial loop's bits.
  std::vector<PairSums> part(threads);
  if (ps.virial) ps.segment_virial = kept_segment_virial(s.N);
  run_in_team(threads, [&](const TeamMember& team) {
    team.each(threads, [&](int t) {
      const auto [lo, hi] = thread_particles(s, t);
      std::fill(s.fx.begin() + lo, s.fx.begin() + hi, 0.0);
      std::fill(s.fy.begin() + lo, s.fy.begin() + hi, 0.0);
      part[t] = pair_forces_owned(s, ps, t);
    });
  });
  return summed_in_thread_order(part, [](const PairSums& p) -> const PairSums& { return p; }, ps.segment_virial, s.N);
}

}  // namespace jamflow::sim
