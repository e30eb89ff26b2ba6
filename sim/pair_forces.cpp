// Forces over the list: the dispatch to the pair loop of sim/pair_loop.hpp (baseline or AVX
// build of the same code), positions packing, and the threaded public entry point.

#include "sim/pair_forces.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/integrator.hpp"

#define JAMFLOW_PAIR_LOOP_NS pair_loop_base
#include "sim/pair_loop.hpp"
#undef JAMFLOW_PAIR_LOOP_NS

namespace jamflow::sim {
#ifdef JAMFLOW_AVX_CLONES
namespace pair_loop_avx {
PairSums chunk_of_list(State& s, const PairStep& ps, int c, int chunks, double* fx, double* fy, double* bx, double* by);
}
#endif

PairStep pair_step(const State& s, double offset, long long wraps, std::uint8_t stamp, double zeta, bool virial,
                   bool track) {
  return {ImageTable(s.L, offset + static_cast<double>(wraps) * s.L, s.gamma_dot), zeta, stamp, virial, track};
}

PairStep pair_step(const State& s, double zeta, bool virial, bool track) {
  return pair_step(s, s.offset, s.list.offset_wraps, s.list.contact_stamp, zeta, virial, track);
}

PairSums pair_forces_chunk(State& s, const PairStep& ps, int c, int chunks, double* fx, double* fy, double* bx,
                           double* by) {
#ifdef JAMFLOW_AVX_CLONES
  static const bool avx = __builtin_cpu_supports("avx");
  if (avx) return pair_loop_avx::chunk_of_list(s, ps, c, chunks, fx, fy, bx, by);
#endif
  return pair_loop_base::chunk_of_list(s, ps, c, chunks, fx, fy, bx, by);
}

bool force_owners_current(const State& s, int chunks) {
  return s.list.owner_chunks == chunks && s.list.owner_build == s.list.builds &&
         s.list.force_owner.size() == static_cast<std::size_t>(s.N);
}

void assign_force_owners(State& s, int chunks) {
  NeighbourList& list = s.list;
  list.force_owner.assign(s.N, no_owner);
  auto mark = [&](std::int32_t p, std::uint8_t c) {
    std::uint8_t& o = list.force_owner[p];
    o = o == no_owner || o == c ? c : shared_owner;
  };
  for (int c = 0; c < chunks; ++c) {
    const auto owner = static_cast<std::uint8_t>(c);
    const PairChunk r = pair_chunk(list, c, chunks);
    for (std::size_t k = r.begin; k < r.end; ++k) mark(list.i[k], owner), mark(list.j[k], owner);
    for (std::size_t k = r.image_begin; k < r.image_end; ++k) mark(list.i[k], owner), mark(list.j[k], owner);
  }
  list.shared.clear();
  for (int p = 0; p < s.N; ++p)
    if (list.force_owner[p] == shared_owner) list.shared.push_back(p);
  list.owner_chunks = chunks;
  list.owner_build = list.builds;
}

void add_thread_buffers(State& s, int chunks, int begin, int end) {
  const std::size_t n = static_cast<std::size_t>(s.N);
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  for (int c = 1; c < chunks; ++c) {
    double* __restrict bx = s.thread_fx.data() + (c - 1) * n;
    double* __restrict by = s.thread_fy.data() + (c - 1) * n;
#pragma omp simd
    for (int k = begin; k < end; ++k) {
      fx[k] += bx[k];
      fy[k] += by[k];
      bx[k] = 0;
      by[k] = 0;
    }
  }
}

void reserve_thread_buffers(State& s, int chunks) {
  const std::size_t n = static_cast<std::size_t>(s.N) * static_cast<std::size_t>(std::max(0, chunks - 1));
  if (s.thread_fx.size() != n) s.thread_fx.assign(n, 0.0), s.thread_fy.assign(n, 0.0);
}

PairSums compute_pair_forces(State& s, const SpringDashpot& law, bool virial, bool track, PairPass pass) {
  complete_kick(s);  // the forces are overwritten: a pending kick must have used them
  if (track) s.list.begin_tracked_evaluation();
  PairStep ps = pair_step(s, law.zeta, virial, track);
  ps.pass = pass;
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  const int chunks = std::max(1, s.threads);
  if (chunks == 1) return pair_forces_chunk(s, ps, 0, 1, s.fx.data(), s.fy.data());
  // A fixed number of chunks (= threads): chunk 0 adds into s.fx, chunk c > 0 into its own
  // buffer; the buffers are added in chunk order (bit-identical for a given thread count, and
  // the same order as the integrator's step) and left zero.
  reserve_thread_buffers(s, chunks);
  const std::size_t n = static_cast<std::size_t>(s.N);
  std::vector<PairSums> part(chunks);
#pragma omp parallel num_threads(chunks)
  {
#pragma omp for schedule(static, 1)
    for (int c = 0; c < chunks; ++c) {
      double* bx = c == 0 ? s.fx.data() : s.thread_fx.data() + (c - 1) * n;
      double* by = c == 0 ? s.fy.data() : s.thread_fy.data() + (c - 1) * n;
      part[c] = pair_forces_chunk(s, ps, c, chunks, bx, by);
    }
#pragma omp for schedule(static, 1)
    for (int c = 0; c < chunks; ++c) add_thread_buffers(s, chunks, s.N * c / chunks, s.N * (c + 1) / chunks);
  }
  PairSums sums = part[0];
  for (int c = 1; c < chunks; ++c) sums.add(part[c]);
  return sums;
}

}  // namespace jamflow::sim
