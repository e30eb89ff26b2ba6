#include "sim/integrator.hpp"

#include <algorithm>

#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"

namespace jamflow::sim {
namespace {

/// Half kick and drift of particles [begin, end); returns the largest squared non-affine
/// displacement since the build. Vectorised: __restrict plus an explicit simd max reduction.
double kick_drift(State& s, double dt, int begin, int end) {
  const double h = 0.5 * dt, g = s.gamma_dot;
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  double* __restrict ux = s.ux.data();
  double* __restrict uy = s.uy.data();
  double drift2 = 0;
#pragma omp simd reduction(max : drift2)
  for (int k = begin; k < end; ++k) {
    vx[k] += h * fx[k];
    vy[k] += h * fy[k];
    // Non-affine displacement: the peculiar velocity v − γ̇ y e_x integrated since the build.
    ux[k] += (vx[k] - g * y[k]) * dt;
    uy[k] += vy[k] * dt;
    x[k] += vx[k] * dt;
    y[k] += vy[k] * dt;
    drift2 = std::max(drift2, ux[k] * ux[k] + uy[k] * uy[k]);
  }
  return drift2;
}

void kick(State& s, double dt, int begin, int end) {
  const double h = 0.5 * dt;
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
#pragma omp simd
  for (int k = begin; k < end; ++k) {
    vx[k] += h * fx[k];
    vy[k] += h * fy[k];
  }
}

}  // namespace

PairSums velocity_verlet_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track) {
  const int n = s.N, threads = s.threads;
  double drift2 = 0;
  if (threads > 1) {
    // The max is exact in any order: bit-identical whatever the thread count.
#pragma omp parallel for reduction(max : drift2) num_threads(threads) schedule(static, 1)
    for (int c = 0; c < threads; ++c) drift2 = std::max(drift2, kick_drift(s, dt, n * c / threads, n * (c + 1) / threads));
  } else {
    drift2 = kick_drift(s, dt, 0, n);
  }
  // No wrapping here: between builds the list's image codes carry the boundary crossings.
  s.offset = advance_offset(s.offset, s.gamma_dot, s.L, dt, &s.list.offset_wraps);
  s.list.strain_since_build += s.gamma_dot * dt;
  s.list.max_drift2 = std::max(s.list.max_drift2, drift2);
  if (needs_rebuild(s.list)) build_neighbour_list(s);

  const PairSums sums = compute_pair_forces(s, law, virial, track);
  if (threads > 1) {
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int c = 0; c < threads; ++c) kick(s, dt, n * c / threads, n * (c + 1) / threads);
  } else {
    kick(s, dt, 0, n);
  }
  return sums;
}

PairSums initial_forces(State& s, const SpringDashpot& law, bool track) {
  if (s.list.i.empty() && s.list.builds == 0) build_neighbour_list(s);
  return compute_pair_forces(s, law, false, track);
}

}  // namespace jamflow::sim
