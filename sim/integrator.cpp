#include "sim/integrator.hpp"

#include <algorithm>

#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"

namespace jamflow::sim {

PairSums velocity_verlet_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track) {
  const int n = s.N;
  const double h = 0.5 * dt, g = s.gamma_dot;
  const int threads = s.threads;
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  const double* __restrict fx = s.fx.data();
  const double* __restrict fy = s.fy.data();
  double* __restrict ux = s.ux.data();
  double* __restrict uy = s.uy.data();
  double drift2 = 0;
#pragma omp parallel for simd reduction(max : drift2) num_threads(threads) if (threads > 1)
  for (int k = 0; k < n; ++k) {
    vx[k] += h * fx[k];
    vy[k] += h * fy[k];
    // Non-affine displacement: the peculiar velocity v − γ̇ y e_x integrated since the build.
    ux[k] += (vx[k] - g * y[k]) * dt;
    uy[k] += vy[k] * dt;
    x[k] += vx[k] * dt;
    y[k] += vy[k] * dt;
    drift2 = std::max(drift2, ux[k] * ux[k] + uy[k] * uy[k]);
  }
  // No wrapping here: between builds the list's image codes carry the boundary crossings.
  s.offset = advance_offset(s.offset, g, s.L, dt, &s.list.offset_wraps);
  s.list.strain_since_build += g * dt;
  s.list.max_drift2 = std::max(s.list.max_drift2, drift2);
  if (needs_rebuild(s.list)) build_neighbour_list(s);

  const PairSums sums = compute_pair_forces(s, law, virial, track);
  const double* __restrict fx2 = s.fx.data();
  const double* __restrict fy2 = s.fy.data();
  double* __restrict vx2 = s.vx.data();
  double* __restrict vy2 = s.vy.data();
#pragma omp parallel for simd num_threads(threads) if (threads > 1)
  for (int k = 0; k < n; ++k) {
    vx2[k] += h * fx2[k];
    vy2[k] += h * fy2[k];
  }
  return sums;
}

PairSums initial_forces(State& s, const SpringDashpot& law, bool track) {
  if (s.list.i.empty() && s.list.builds == 0) build_neighbour_list(s);
  return compute_pair_forces(s, law, false, track);
}

}  // namespace jamflow::sim
