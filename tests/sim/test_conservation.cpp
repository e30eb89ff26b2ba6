// Conservation laws of the integrator: energy at e = 1 without shear, and total peculiar
// momentum under shear with dissipation (pair forces are equal and opposite; the boundary
// changes v_x and γ̇ y by the same γ̇L on crossing).

#include <gtest/gtest.h>

#include <cmath>

#include "random_state.hpp"
#include "sim/integrator.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::random_state;

namespace {

double total_energy(const State& s) {
  double e = 0;
  for (int k = 0; k < s.N; ++k) e += 0.5 * (s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k]);
  for (const auto& [a, b] : brute_force_pairs(s, 0.0)) {
    const PairVector r = nearest_image(s.x(a), s.y(a), s.x(b), s.y(b), s.L, 1 / s.L, s.offset);
    const double d = 0.5 * (s.diameter[a] + s.diameter[b]) - std::sqrt(r.dx * r.dx + r.dy * r.dy);
    e += 0.5 * d * d;
  }
  return e;
}

}  // namespace

TEST(Conservation, EnergyAtUnitRestitutionWithoutShear) {
  // Random packing with overlaps up to ~0.5 σ (elastic energy ≫ kinetic at the start, a
  // violent test): velocity Verlet keeps a shadow energy, so the error is a bounded O(Δt²)
  // fluctuation, not a drift. Measured |ΔE|/E ≈ 2e-3 at Δt = 0.05 (t_c/44); the bound 5e-3
  // leaves a factor 2.5, while a first-order integrator or a sign error is off by O(1).
  State s = random_state(300, 0.8, 5);
  const SpringDashpot elastic{0.0};
  initial_forces(s, elastic, false);
  const double e0 = total_energy(s);
  double worst = 0;
  for (int step = 0; step < 4000; ++step) {
    velocity_verlet_step(s, elastic, 0.05, false, false);
    if (step % 100 == 99) worst = std::max(worst, std::abs(total_energy(s) / e0 - 1));
  }
  EXPECT_LT(worst, 5e-3);
  // Halving the step cuts the fluctuation by ~4 (second order).
  State t = random_state(300, 0.8, 5);
  initial_forces(t, elastic, false);
  double worst_half = 0;
  for (int step = 0; step < 8000; ++step) {
    velocity_verlet_step(t, elastic, 0.025, false, false);
    if (step % 200 == 199) worst_half = std::max(worst_half, std::abs(total_energy(t) / e0 - 1));
  }
  EXPECT_LT(worst_half, 0.4 * worst);
}

TEST(Conservation, PeculiarMomentumUnderShearAndDissipation) {
  State s = random_state(400, 0.78, 9);
  double mx = 0, my = 0;
  for (int k = 0; k < s.N; ++k) mx += s.vx[k] / s.N, my += s.vy[k] / s.N;
  s.gamma_dot = 2e-3;
  for (int k = 0; k < s.N; ++k) s.vx[k] += -mx + s.gamma_dot * s.y(k), s.vy[k] -= my;
  const SpringDashpot law{0.3};
  initial_forces(s, law, false);
  auto peculiar = [&](double& px, double& py, double& scale) {
    px = py = scale = 0;
    for (int k = 0; k < s.N; ++k) {
      const double p = s.vx[k] - s.gamma_dot * s.y(k);
      px += p, py += s.vy[k], scale += std::abs(p) + std::abs(s.vy[k]);
    }
  };
  int crossings = 0;
  for (int step = 0; step < 3000; ++step) {
    std::vector<double> y_by_id(s.N);
    for (int k = 0; k < s.N; ++k) y_by_id[s.id[k]] = s.y(k);
    velocity_verlet_step(s, law, 0.2, false, false);
    for (int k = 0; k < s.N; ++k) crossings += std::abs(s.y(k) - y_by_id[s.id[k]]) > 0.5 * s.L;
  }
  double px, py, scale;
  peculiar(px, py, scale);
  EXPECT_GT(crossings, 0);
  EXPECT_LT(std::abs(px), 1e-12 * scale);
  EXPECT_LT(std::abs(py), 1e-12 * scale);
}
