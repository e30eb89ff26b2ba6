// Forces and the stress of a hand-built configuration (eqs. P:ex and S:calc), including a
// pair across the sheared boundary; the kinetic stress uses peculiar velocities.

#include <gtest/gtest.h>

#include "sim/pair_forces.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/sampler.hpp"

using namespace jamflow::sim;

namespace {

/// L = 10, δ = 2.5, γ̇ = 0.01. A at (3, 4.7); B at (0.98, −4.66), so that its image above sits
/// at (0.98 + δ, −4.66 + L) = A + (0.48, 0.64): r_AB = (−0.48, −0.64), |r| = 0.8, overlap 0.2.
/// B moves with v_x = 0.1, its image with 0.1 + γ̇L = 0.2: v_n = (−0.2, 0)·(−0.6, −0.8) = 0.12,
/// f = 0.2 − ζ 0.12 = 0.14 at ζ = 0.5. C (7, 0) and D (7.9, 0) at rest: overlap 0.1, f = 0.1.
State hand_built() {
  State s;
  s.resize(4);
  s.L = 10;
  s.offset = 2.5;
  s.gamma_dot = 0.01;
  s.list.skin = 0.2;
  s.diameter = {1, 1, 1, 1};
  s.set_positions({3.0, 3.48 - 2.5, 7.0, 7.9}, {4.7, 5.34 - 10, 0.0, 0.0});
  s.vx = {0.0, 0.1, 0.0, 0.0};
  s.vy = {0.0, 0.0, 0.0, 0.0};
  return s;
}

}  // namespace

TEST(Stress, HandBuiltConfigurationAcrossTheBoundary) {
  State s = hand_built();
  build_neighbour_list(s);
  const PairSums sums = compute_pair_forces(s, SpringDashpot{0.5}, true, false);
  EXPECT_EQ(sums.contacts, 2);
  EXPECT_NEAR(sums.virial_trace, 0.8 * 0.14 + 0.9 * 0.1, 1e-14);   // Σ r f
  EXPECT_NEAR(sums.virial_xy, (-0.48) * (-0.64) / 0.8 * 0.14, 1e-14);  // Σ x y / r f
  // Forces on A: f r̂ = 0.14 (−0.6, −0.8); on C: 0.1 (−1, 0). Find them by id after sorting.
  for (int k = 0; k < s.N; ++k) {
    const double fx[] = {-0.084, 0.084, -0.1, 0.1}, fy[] = {-0.112, 0.112, 0, 0};
    EXPECT_NEAR(s.fx[k], fx[s.id[k]], 1e-14) << "particle " << s.id[k];
    EXPECT_NEAR(s.fy[k], fy[s.id[k]], 1e-14) << "particle " << s.id[k];
  }
  // P and S of eqs. P:ex and S:calc with the kinetic part: peculiar momenta
  // p = v − γ̇ y e_x: A (−0.047, 0), B (0.1 + 0.0466, 0), C and D zero.
  Sampler sampler(MeasureFlags{true, true, false, false, false, false});
  sampler.sample(s, sums, 1.0);
  const double pA = -0.01 * 4.7, pB = 0.1 - 0.01 * (5.34 - 10), p2 = pA * pA + pB * pB;
  EXPECT_NEAR(sampler.P.values.at(0), (0.8 * 0.14 + 0.9 * 0.1 + p2) / (2 * 100), 1e-15);
  EXPECT_NEAR(sampler.S.values.at(0), -((-0.48) * (-0.64) / 0.8 * 0.14 + 0.0) / 100, 1e-15);
  EXPECT_NEAR(sampler.T.values.at(0), p2 / (2 * 4), 1e-15);
}

TEST(Stress, KineticStressUsesPeculiarVelocities) {
  // Disks far apart moving exactly with the mean flow γ̇ y e_x carry no kinetic stress and no
  // temperature, however large the flow velocity.
  State s;
  s.resize(3);
  s.L = 20;
  s.gamma_dot = 0.05;
  s.diameter = {1, 1, 1};
  s.set_positions({1, 8, 15}, {-9, 0.5, 9});
  for (int k = 0; k < 3; ++k) s.vx[k] = s.gamma_dot * s.y(k);
  Sampler sampler(MeasureFlags{true, true, false, false, false, false});
  sampler.sample(s, PairSums{}, 1.0);
  EXPECT_NEAR(sampler.T.values.at(0), 0.0, 1e-30);
  EXPECT_NEAR(sampler.P.values.at(0), 0.0, 1e-30);
  EXPECT_NEAR(sampler.S.values.at(0), 0.0, 1e-30);
  // A peculiar velocity (0.1, 0.2) on one disk: T = 0.05/(2·3), S = −0.02/V.
  s.vx[1] += 0.1;
  s.vy[1] = 0.2;
  sampler.sample(s, PairSums{}, 1.0);
  EXPECT_NEAR(sampler.T.values.at(1), 0.05 / 6, 1e-15);
  EXPECT_NEAR(sampler.S.values.at(1), -0.02 / 400, 1e-16);
}
