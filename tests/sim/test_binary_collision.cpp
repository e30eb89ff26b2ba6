// Two-body head-on collisions through the engine's own step: the discrete restitution and
// contact time, averaged over the phase at which contact starts within a step, converge to
// the formulas of paper section 3.1 as Δt → 0 (issue 3).

#include <gtest/gtest.h>

#include <cmath>

#include "sim/contact_law.hpp"
#include "sim/integrator.hpp"
#include "sim/restitution_calibration.hpp"

using namespace jamflow::sim;

namespace {
// 512 phases: the phase average is a quadrature whose own error, ~1e-5 relative in 1 − e,
// is the floor below which "shrinks linearly" cannot be resolved (measured: ≤ 2e-5).
constexpr int phases = 512;
constexpr double quadrature_floor = 5e-5;
}  // namespace

class RestitutionConvergence : public ::testing::TestWithParam<double> {};

TEST_P(RestitutionConvergence, ErrorInOneMinusEShrinksLinearlyAndIsBelowOnePercent) {
  const double e = GetParam(), zeta = damping_from_restitution(e);
  auto rel_err = [&](double dt) {
    return std::abs((1 - phase_averaged_collision(zeta, dt, phases).restitution) - (1 - e)) / (1 - e);
  };
  const double coarse = rel_err(0.02), fine = rel_err(0.005);
  EXPECT_LT(fine, 0.01) << "e = " << e;
  // First order: a quarter of the step gives at most ~a quarter of the error.
  EXPECT_LE(fine, 0.3 * coarse + quadrature_floor) << "coarse " << coarse << " fine " << fine;
}

TEST_P(RestitutionConvergence, ContactTimeConverges) {
  const double e = GetParam(), zeta = damping_from_restitution(e), t_c = contact_time(zeta);
  const double coarse = std::abs(phase_averaged_collision(zeta, 0.02, phases).contact_time / t_c - 1);
  const double fine = std::abs(phase_averaged_collision(zeta, 0.005, phases).contact_time / t_c - 1);
  EXPECT_LT(fine, 2e-3);
  EXPECT_LE(fine, 0.3 * coarse + 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Restitutions, RestitutionConvergence, ::testing::Values(0.1, 0.9, 0.99, 0.999));

TEST(BinaryCollision, ElasticCollisionIsElastic) {
  // e = 1 (ζ = 0): no dissipation, only the kink of the force at contact start and end costs
  // energy, O((Δt/t_c)³) ≈ 1e-5 at Δt = 0.05 (measured 1.7e-7) — far below the O(Δt) error
  // of the dashpot at the same step.
  const BinaryCollision c = phase_averaged_collision(0.0, 0.05, 64);
  EXPECT_NEAR(c.restitution, 1.0, 1e-5);
}

TEST(BinaryCollision, CalibrationHitsTheTargetRestitution) {
  for (double e : {0.1, 0.9}) {
    const double zeta = calibrated_damping(e, 0.2);
    EXPECT_NEAR(phase_averaged_collision(zeta, 0.2).restitution, e, 1e-9);
  }
}

TEST(BinaryCollision, PeculiarMomentumIsConservedToRoundOff) {
  // Two dissipative disks colliding across the sheared boundary: the pair force is equal and
  // opposite, so total momentum is conserved while the boundary adds ±γ̇L only on crossing.
  State s;
  s.resize(2);
  s.L = 10;
  s.gamma_dot = 0.01;
  s.offset = 3.3;
  s.list.skin = 0.3;
  s.diameter = {1.0, 0.5};
  s.set_positions({2.0, 2.0 - 3.3 + 0.1}, {4.6, -4.7});  // j sits near the bottom; its image above is near i
  s.vx = {0.01, -0.02};
  s.vy = {0.05, -0.04};
  const SpringDashpot law{damping_from_restitution(0.5)};
  initial_forces(s, law, false);
  double px0 = s.vx[0] + s.vx[1], py0 = s.vy[0] + s.vy[1];
  bool touched = false;
  for (int k = 0; k < 400; ++k) {
    double y_before[2];
    for (int i = 0; i < 2; ++i) y_before[s.id[i]] = s.y(i);
    const PairSums sums = velocity_verlet_step(s, law, 0.02, true, false);
    touched |= sums.contacts > 0;
    // A crossing changes v_x by ∓γ̇L: account for it to compare the pair force's effect alone.
    // (Rebuilds re-sort the particles, so follow them by id.)
    for (int i = 0; i < 2; ++i) {
      const double before = y_before[s.id[i]];
      if (before - s.y(i) > 0.5 * s.L) px0 -= s.gamma_dot * s.L;
      if (s.y(i) - before > 0.5 * s.L) px0 += s.gamma_dot * s.L;
    }
  }
  EXPECT_TRUE(touched);
  EXPECT_NEAR(s.vx[0] + s.vx[1], px0, 1e-15);
  EXPECT_NEAR(s.vy[0] + s.vy[1], py0, 1e-15);
}
