#include "sim/integrator.hpp"

#include <algorithm>
#include <vector>

#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"

// AVX clones of the kick loops on x86-64 (no FMA: the same bits as the baseline clone).
#ifdef JAMFLOW_AVX_CLONES
#define JAMFLOW_KICK_CLONES [[gnu::target_clones("avx", "default")]]
#else
#define JAMFLOW_KICK_CLONES
#endif

namespace jamflow::sim {
namespace {

/// Half kick and drift of particles [begin, end); returns the largest squared non-affine
/// displacement since the build. Also zeroes the forces just used (the pair loop adds into
/// them: no separate memset pass) and writes the interleaved positions the pair loop reads.
/// Vectorised: __restrict plus an explicit simd max reduction; an AVX clone where the CPU has
/// it (no FMA: the same IEEE operations, so the same bits on every machine).
JAMFLOW_KICK_CLONES double kick_drift(State& s, double dt, int begin, int end) {
  const double h = 0.5 * dt, g = s.gamma_dot;
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict ux = s.ux.data();
  double* __restrict uy = s.uy.data();
  double* __restrict xy = s.xy.data();
  double drift2 = 0;
#pragma omp simd reduction(max : drift2)
  for (int k = begin; k < end; ++k) {
    vx[k] += h * fx[k];
    vy[k] += h * fy[k];
    fx[k] = 0;
    fy[k] = 0;
    // Non-affine displacement: the peculiar velocity v − γ̇ y e_x integrated since the build.
    ux[k] += (vx[k] - g * y[k]) * dt;
    uy[k] += vy[k] * dt;
    x[k] += vx[k] * dt;
    y[k] += vy[k] * dt;
    xy[2 * k] = x[k];
    xy[2 * k + 1] = y[k];
    drift2 = std::max(drift2, ux[k] * ux[k] + uy[k] * uy[k]);
  }
  return drift2;
}

/// Second half kick of particles [begin, end), after adding the force buffers of chunks
/// 1 … chunks−1 into fx, fy in chunk order (and zeroing them for the next step).
JAMFLOW_KICK_CLONES void reduce_kick(State& s, double dt, int chunks, int begin, int end) {
  const double h = 0.5 * dt;
  const std::size_t n = static_cast<std::size_t>(s.N);
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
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
#pragma omp simd
  for (int k = begin; k < end; ++k) {
    vx[k] += h * fx[k];
    vy[k] += h * fy[k];
  }
}

/// Between drift and forces (one thread): the Lees–Edwards offset and the list criterion.
/// True when the list must be rebuilt.
bool advance_box(State& s, double dt, double drift2) {
  // No wrapping here: between builds the list's image codes carry the boundary crossings.
  s.offset = advance_offset(s.offset, s.gamma_dot, s.L, dt, &s.list.offset_wraps);
  s.list.strain_since_build += s.gamma_dot * dt;
  s.list.max_drift2 = std::max(s.list.max_drift2, drift2);
  return needs_rebuild(s.list);
}

/// After a rebuild (which moved particles back into the box and re-sorted them) and before
/// the forces (one thread): the interleaved positions, the contact stamp.
void before_forces(State& s, bool rebuilt, bool track) {
  if (rebuilt) pack_positions(s);
  if (track) s.list.begin_tracked_evaluation();
}

}  // namespace

PairSums velocity_verlet_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track) {
  const int n = s.N, chunks = std::max(1, s.threads);
  if (s.xy.size() != 2 * static_cast<std::size_t>(n)) s.xy.resize(2 * static_cast<std::size_t>(n));
  BuildScratch scratch;  // shared by the team when the list is rebuilt
  if (chunks == 1) {
    const bool rebuild = advance_box(s, dt, kick_drift(s, dt, 0, n));
    if (rebuild) build_neighbour_list_in_team(s, scratch);
    before_forces(s, rebuild, track);
    const PairSums sums = pair_forces_chunk(s, law.zeta, virial, track, 0, 1, s.fx.data(), s.fy.data());
    reduce_kick(s, dt, 1, 0, n);
    return sums;
  }
  // One parallel region per step; chunk c of the particles and of the list is always chunk c
  // (whatever thread runs it), and its forces go to buffer c, added in chunk order: the
  // result is bit-identical for a given thread count. The drift maximum is exact in any order,
  // and the list built by the team is the serial one.
  reserve_thread_buffers(s, chunks);
  const std::size_t N = static_cast<std::size_t>(n);
  std::vector<double> drift(chunks, 0.0);
  std::vector<PairSums> part(chunks);
  bool rebuild = false;
#pragma omp parallel num_threads(chunks)
  {
#pragma omp for schedule(static, 1)
    for (int c = 0; c < chunks; ++c) drift[c] = kick_drift(s, dt, n * c / chunks, n * (c + 1) / chunks);
    // Barriers cost microseconds on these VMs, so a step has only the ones it needs: after the
    // drift, after the box update (+ the build's own when it rebuilds), after the pairs, and
    // the region's end.
#pragma omp single
    {
      rebuild = advance_box(s, dt, *std::max_element(drift.begin(), drift.end()));
      if (!rebuild) before_forces(s, false, track);
    }
    if (rebuild) {  // the same branch on every thread: `rebuild` was set before the barrier
      build_neighbour_list_in_team(s, scratch);
#pragma omp single
      before_forces(s, true, track);
    }
#pragma omp for schedule(static, 1)
    for (int c = 0; c < chunks; ++c) {
      double* bx = c == 0 ? s.fx.data() : s.thread_fx.data() + (c - 1) * N;
      double* by = c == 0 ? s.fy.data() : s.thread_fy.data() + (c - 1) * N;
      part[c] = pair_forces_chunk(s, law.zeta, virial, track, c, chunks, bx, by);
    }
#pragma omp for schedule(static, 1) nowait
    for (int c = 0; c < chunks; ++c) reduce_kick(s, dt, chunks, n * c / chunks, n * (c + 1) / chunks);
  }
  PairSums sums = part[0];
  for (int c = 1; c < chunks; ++c) sums.add(part[c]);
  return sums;
}

PairSums initial_forces(State& s, const SpringDashpot& law, bool track) {
  if (s.list.i.empty() && s.list.builds == 0) build_neighbour_list(s);
  return compute_pair_forces(s, law, false, track);
}

}  // namespace jamflow::sim
