#include "sim/restitution_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "sim/contact_law.hpp"
#include "sim/integrator.hpp"
#include "sim/neighbour_list.hpp"

namespace jamflow::sim {

BinaryCollision head_on_collision(double zeta, double dt, double phase) {
  // Two disks on the x axis approaching at relative speed 1 (the linear law makes e and t_c
  // independent of the speed); the contact starts at t0 = (1 − phase) dt, i.e. a fraction
  // `phase` of a step before the next step boundary.
  const double speed = 1.0, t0 = (1.0 - phase) * dt;
  State s;
  s.resize(2);
  s.L = 20;
  s.list.skin = 0.5;
  s.diameter = {1.0, 1.0};
  s.set_positions({5.0, 5.0 + 1.0 + speed * t0}, {0.0, 0.0});
  s.vx = {0.5 * speed, -0.5 * speed};
  const SpringDashpot law{zeta};
  initial_forces(s, law, false);
  double prev_r = s.x(1) - s.x(0), t = 0, start = -1, end = -1;
  for (int step = 0; step < 1000000; ++step) {
    velocity_verlet_step(s, law, dt, false, false);
    t += dt;
    const double r = s.x(1) - s.x(0);
    if (start < 0 && r < 1.0) start = t - dt + dt * (prev_r - 1.0) / (prev_r - r);
    if (start >= 0 && end < 0 && r >= 1.0) end = t - dt + dt * (1.0 - prev_r) / (r - prev_r);
    prev_r = r;
    if (end >= 0 && s.fx[0] == 0.0) break;
  }
  return {(s.vx[1] - s.vx[0]) / speed, end - start};
}

BinaryCollision phase_averaged_collision(double zeta, double dt, int phases) {
  BinaryCollision mean{0, 0};
  for (int k = 0; k < phases; ++k) {
    const BinaryCollision c = head_on_collision(zeta, dt, (k + 0.5) / phases);
    mean.restitution += c.restitution / phases;
    mean.contact_time += c.contact_time / phases;
  }
  return mean;
}

namespace {

// Phases in proportion to Δt/t_c (2048 from Δt = t_c/20 up, at least 32): a collision lasts
// t_c/Δt steps, and the phase spread that the quadrature must resolve shrinks with Δt (0.0054
// at Δt = 0.2, 6e-5 at 0.02 for e → 1), so the cost per quadrature stays ~2048 × 20 steps.
int quadrature_phases(double e, double dt) {
  const double t_c = contact_time(damping_from_restitution(e));
  return static_cast<int>(std::clamp(20.0 * calibration_phases * dt / t_c, 32.0, double{calibration_phases}));
}

// Both quadrature results are functions of (e, dt) alone and cost milliseconds to seconds:
// computed once per process (every run of a campaign shares them), under a lock.
template <class Compute>
double cached(std::map<std::pair<double, double>, double>& cache, double e, double dt, Compute compute) {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  if (auto it = cache.find({e, dt}); it != cache.end()) return it->second;
  return cache[{e, dt}] = compute();
}

}  // namespace

double calibrated_damping(double e, double dt) {
  if (e >= 1) return 0;
  static std::map<std::pair<double, double>, double> cache;
  return cached(cache, e, dt, [&] {
    // The discrete restitution falls monotonically with ζ: g(ζ) = ē(ζ) − e has one root in the
    // bracket. Illinois regula falsi (Dowell & Jarratt 1971) needs ~10 quadratures where
    // bisection to 1e-13 needed ~45. Tolerance 1e-12 in ē: 1e-8 of 1 − e at e = 0.9999.
    const int phases = quadrature_phases(e, dt);
    auto g = [&](double zeta) { return phase_averaged_collision(zeta, dt, phases).restitution - e; };
    // Bracket by doubling from the continuous-formula ζ, never near critical damping (ζ → √2,
    // where a collision barely ends and one quadrature costs minutes): ē(0) > e always.
    double lo = 0, g_lo = g(0), hi = damping_from_restitution(e), g_hi = g(hi);
    while (g_hi > 0 && hi < 1.0) {
      lo = hi, g_lo = g_hi;
      hi = std::min(2 * hi, 1.0);
      g_hi = g(hi);
    }
    double zeta = hi;
    int side = 0;
    for (int it = 0; it < 100 && g_hi < 0 && hi - lo > 1e-15; ++it) {
      zeta = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
      if (!(zeta > lo && zeta < hi)) zeta = 0.5 * (lo + hi);
      const double gz = g(zeta);
      if (std::abs(gz) <= 1e-12) break;
      if (gz > 0) {
        lo = zeta, g_lo = gz;
        if (side == -1) g_hi *= 0.5;
        side = -1;
      } else {
        hi = zeta, g_hi = gz;
        if (side == 1) g_lo *= 0.5;
        side = 1;
      }
    }
    return zeta;
  });
}

double uncalibrated_mean_restitution(double e, double dt) {
  static std::map<std::pair<double, double>, double> cache;
  return cached(cache, e, dt, [&] {
    return phase_averaged_collision(damping_from_restitution(e), dt, quadrature_phases(e, dt)).restitution;
  });
}

}  // namespace jamflow::sim
