#include "sim/restitution_calibration.hpp"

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
  s.x = {5.0, 5.0 + 1.0 + speed * t0};
  s.y = {0.0, 0.0};
  s.vx = {0.5 * speed, -0.5 * speed};
  const SpringDashpot law{zeta};
  initial_forces(s, law, false);
  double prev_r = s.x[1] - s.x[0], t = 0, start = -1, end = -1;
  for (int step = 0; step < 1000000; ++step) {
    velocity_verlet_step(s, law, dt, false, false);
    t += dt;
    const double r = s.x[1] - s.x[0];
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

double calibrated_damping(double e, double dt) {
  if (e >= 1) return 0;
  static std::mutex mutex;
  static std::map<std::pair<double, double>, double> cache;
  std::lock_guard lock(mutex);
  if (auto it = cache.find({e, dt}); it != cache.end()) return it->second;
  // The discrete restitution falls monotonically with ζ.
  double lo = 0, hi = std::min(1.4, 2 * damping_from_restitution(e) + 0.1);
  for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (phase_averaged_collision(mid, dt).restitution > e ? lo : hi) = mid;
  }
  const double zeta = 0.5 * (lo + hi);
  cache[{e, dt}] = zeta;
  return zeta;
}

}  // namespace jamflow::sim
