#include "sim/overlap_removal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/contact_law.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/pair_forces.hpp"

namespace jamflow::sim {

double elastic_energy(const State& s) {
  double e = 0;
  for (std::size_t k = 0; k < s.list.size(); ++k) {
    const int i = s.list.i(k), j = s.list.j(k);
    const PairVector r = nearest_image(s.x(i), s.y(i), s.x(j), s.y(j), s.L, 1 / s.L, s.offset);
    const double sigma = 0.5 * (s.diameter[i] + s.diameter[j]);
    const double d = sigma - std::sqrt(r.dx * r.dx + r.dy * r.dy);
    if (d > 0) e += 0.5 * d * d;
  }
  return e;
}

namespace {

// FIRE's constants as Bitzek et al. give them (N_min = 5, f_inc 1.1, f_dec 0.5, α_start 0.1,
// f_α 0.99). Time steps in sqrt(m/k): a particle with ~6 contacts oscillates at ω ≈ sqrt(12),
// so the semi-implicit Euler step stays stable below ~0.55; FIRE's own resets handle the rest.
constexpr int delay = 5;
constexpr double dt_start = 0.1, dt_max = 0.5, dt_min = 0.02;
constexpr double grow = 1.1, shrink = 0.5, alpha_start = 0.1, alpha_shrink = 0.99;
constexpr double displacement_cap = 0.05;  // σ0 per iteration: the list's skin is 0.1–0.3
constexpr int check_every = 100, stalled_checks = 3;
constexpr double progress = 0.98;  // an energy above 0.98 × the best so far is no progress

struct Sums {
  double power = 0, v2 = 0, f2 = 0;  // F·v, v·v, F·F over all particles
};

Sums sums(const State& s) {
  Sums r;
  for (int k = 0; k < s.N; ++k) {
    r.power += s.fx[k] * s.vx[k] + s.fy[k] * s.vy[k];
    r.v2 += s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k];
    r.f2 += s.fx[k] * s.fx[k] + s.fy[k] * s.fy[k];
  }
  return r;
}

}  // namespace

OverlapRemoval remove_overlaps(State& s) {
  const SpringDashpot law{0.0};
  OverlapRemoval out;
  std::fill(s.vx.begin(), s.vx.end(), 0.0);
  std::fill(s.vy.begin(), s.vy.end(), 0.0);
  double dt = dt_start, alpha = alpha_start;
  int uphill_free = 0;  // iterations since the power F·v was last ≤ 0
  double best = std::numeric_limits<double>::infinity();
  int stalled = 0;
  long long it = 0;
  for (; it < overlap_removal_cap; ++it) {
    compute_pair_forces(s, law, false, false);
    if (it % check_every == 0) {
      const double e = elastic_energy(s) / s.N;
      out.energy_per_particle = e;
      if (out.converged()) break;
      stalled = e > progress * best ? stalled + 1 : 0;
      if (stalled >= stalled_checks) break;
      best = std::min(best, e);
    }
    const Sums g = sums(s);
    const bool downhill = g.power > 0;
    if (downhill) {
      if (++uphill_free > delay) dt = std::min(dt * grow, dt_max), alpha *= alpha_shrink;
    } else {
      uphill_free = 0;
      if (it >= delay) dt = std::max(dt * shrink, dt_min);  // FIRE 2.0: no shrinking at the start
      alpha = alpha_start;
    }
    // After v += dt F (from v = 0 going uphill): |v|² in closed form, for the mixing
    // v ← (1 − α) v + α |v| F/|F| (FIRE's eq. 1).
    const double v2 = (downhill ? g.v2 + 2 * dt * g.power : 0.0) + dt * dt * g.f2;
    const double to_force = g.f2 > 0 ? alpha * std::sqrt(v2 / g.f2) : 0.0;
    double drift2 = 0;
    for (int k = 0; k < s.N; ++k) {
      // Going uphill FIRE 2.0 steps back half a step and stops (x −= dt v / 2, v = 0).
      double dx = downhill ? 0.0 : -0.5 * dt * s.vx[k], dy = downhill ? 0.0 : -0.5 * dt * s.vy[k];
      double vx = (downhill ? s.vx[k] : 0.0) + dt * s.fx[k], vy = (downhill ? s.vy[k] : 0.0) + dt * s.fy[k];
      vx = (1 - alpha) * vx + to_force * s.fx[k];
      vy = (1 - alpha) * vy + to_force * s.fy[k];
      dx += dt * vx, dy += dt * vy;
      const double m = std::sqrt(dx * dx + dy * dy);
      if (m > displacement_cap) dx *= displacement_cap / m, dy *= displacement_cap / m;
      s.vx[k] = vx, s.vy[k] = vy;
      s.x(k) += dx, s.y(k) += dy;
      s.ux[k] += dx, s.uy[k] += dy;
      drift2 = std::max(drift2, s.ux[k] * s.ux[k] + s.uy[k] * s.uy[k]);
    }
    s.list.max_drift2 = std::max(s.list.max_drift2, drift2);
    if (needs_rebuild(s.list)) build_neighbour_list(s);
  }
  out.iterations = it;
  std::fill(s.vx.begin(), s.vx.end(), 0.0);
  std::fill(s.vy.begin(), s.vy.end(), 0.0);
  return out;
}

}  // namespace jamflow::sim
