// Numerical-stability stress suite, long form (issue 7): the same limits at sizes and
// strains that take minutes; labels "stress" and "long", run on demand (ctest -L long).

#include "stress_support.hpp"

using namespace stress;

TEST(StressLongN, TwoHundredThousandParticles) {
  // N = 200 000 bidisperse at φ = 0.8: preparation (most of the ~130 s) plus ~56 sheared steps; finite values,
  // Σ v_y at round-off × N.
  const Case c = run_case({{"N", 200000}, {"phi", 0.80}, {"e", 0.9}, {"tau_c", 1e-2}, {"dispersity", "bi"},
                           {"strain_equil", 0.0}, {"strain_sample", 0.05}, {"sample_every", 10}, {"seed", 11}});
  expect_done_and_sensible(c);
  expect_vy_momentum_conserved(c);
  report("N=200000", c);
}

TEST(StressLongLeesEdwards, Strain1000AtSoftTauC) {
  // τ_c* = 1e-2, N = 256 dense bidisperse: ~1.1e6 steps, the offset wraps 1000 times.
  const Case c = run_case({{"N", 256}, {"phi", 0.8}, {"dispersity", "bi"}, {"e", 0.9}, {"tau_c", 1e-2},
                           {"strain_equil", 0.0}, {"strain_sample", 1000.0}, {"sample_every", 100},
                           {"seed", 5}});
  report("strain 1000, N=256", c);
  expect_done_and_sensible(c);
  expect_offset_precise(c);
  expect_vy_momentum_conserved(c);
}

TEST(StressLongTauC, VeryStiffReachesTheRigidLimitOfSofterRuns) {
  // τ_c* = 1.11e-6 sheared into its steady state (strain 0.5 + 2, 2.5e7 steps at N = 256) must
  // be the near-rigid flow that τ_c* = 1.11e-4 already is: P* and T* equal within 3 combined
  // errors (softness lowers P* by about Z, 2 % at 1.11e-4: corrected for), and the contacts
  // rigid-like: Z = τ_cE* = t_c/t_E (appendix A) with t_c the same in both (m = k = 1: τ_c*
  // = t_c γ̇ changes through γ̇), so Z goes with the collision rate per unit time, and in the
  // rigid limit the rate per unit strain 1/τ_E* is the same: Z falls by the τ_c* ratio, 0.01.
  const json j = {{"N", 256},         {"phi", 0.80},         {"e", 0.9},           {"dispersity", "bi"},
                  {"strain_equil", 0.5}, {"strain_sample", 2.0}, {"seed", 3}};
  json stiff = j, soft = j;
  stiff["tau_c"] = 1.11e-6;
  soft["tau_c"] = 1.11e-4;
  soft["strain_sample"] = 16.0;  // cheap here: 100× fewer steps per strain
  const Case c6 = run_case(stiff), c4 = run_case(soft);
  report("tau_c=1.11e-6, N=256, strain 0.5 + 2", c6);
  report("tau_c=1.11e-4, N=256, strain 0.5 + 16", c4);
  expect_done_and_sensible(c6);
  expect_done_and_sensible(c4);
  const auto& s6 = c6.out.summary;
  const auto& s4 = c4.out.summary;
  const double Z6 = mean_of(s6, "Z"), Z4 = mean_of(s4, "Z");
  auto err = [](const json& s, const char* k) { return s[k]["err"].get<double>(); };
  const double P4_rigid = mean_of(s4, "P_star") * (1 + Z4 - Z6);
  EXPECT_NEAR(mean_of(s6, "P_star"), P4_rigid, 3 * std::hypot(err(s6, "P_star"), err(s4, "P_star")));
  EXPECT_NEAR(mean_of(s6, "T_star"), mean_of(s4, "T_star"), 3 * std::hypot(err(s6, "T_star"), err(s4, "T_star")));
  const double rate_ratio = mean_of(s6, "collision_rate") / mean_of(s4, "collision_rate");
  EXPECT_NEAR(Z6 / Z4, rate_ratio, 0.15 * rate_ratio);
  EXPECT_NEAR(Z6 / Z4, 0.01, 0.15 * 0.01);
  EXPECT_NEAR(Z6 / mean_of(s6, "tau_cE_star"), 1.0, 0.15);
  expect_vy_momentum_conserved(c6);
}

TEST(StressLongTauC, VeryStiffLongerStrain) {
  // τ_c* = 1.11e-6 at N = 1024: strain 1e-2 ≈ 1e5 steps.
  const Case c = run_case({{"N", 1024}, {"phi", 0.80}, {"e", 0.9}, {"tau_c", 1.11e-6}, {"dispersity", "bi"},
                           {"strain_equil", 0.0}, {"strain_sample", 1e-2}, {"sample_every", 20}, {"seed", 2}});
  report("tau_c=1.11e-6, N=1024", c);
  expect_done_and_sensible(c);
  expect_vy_momentum_conserved(c);
}

TEST(StressLongPhi, FarAboveJammingLarger) {
  const Case c = run_case({{"N", 1024}, {"phi", 0.95}, {"e", 0.9}, {"tau_c", 1e-2}, {"dispersity", "bi"},
                           {"strain_equil", 0.5}, {"strain_sample", 1.0}, {"seed", 4}});
  report("phi=0.95, N=1024", c);
  expect_done_or_clean_failure(c);
  if (c.out.status == RunStatus::done) {
    EXPECT_GT(mean_of(c.out.summary, "Z"), 4.0);
    expect_vy_momentum_conserved(c);
  }
}

TEST(StressLongSizeRatio, OneToTenLarger) {
  const Case c = run_case({{"N", 2048}, {"phi", 0.80}, {"e", 0.9}, {"tau_c", 1e-2}, {"dispersity", "bi"},
                           {"size_ratio", 0.1}, {"strain_equil", 0.5}, {"strain_sample", 1.0}, {"seed", 4}});
  report("size_ratio=0.1, N=2048", c);
  expect_done_or_clean_failure(c);
  if (c.out.status == RunStatus::done) {
    // The big disks carry the stress, the small ones rattle: a sheared flow still dissipates.
    EXPECT_GT(mean_of(c.out.summary, "shear_stress"), 0);
    expect_vy_momentum_conserved(c);
  }
}

TEST(StressLongLeesEdwards, SmallBoxSlowShear) {
  // The small-box case of the short form at τ_c* = 1e-3: T ≈ 1e-6 (speeds ≈ 0.001), so an
  // overlap beyond 0.3 σ is out of reach of the dynamics altogether (~4.4e6 steps to strain 400).
  const Case c = run_case({{"N", 16}, {"phi", 0.3}, {"dispersity", "mono"}, {"e", 0.9}, {"tau_c", 1e-3},
                           {"strain_equil", 0.0}, {"strain_sample", 400.0}, {"sample_every", 100}, {"seed", 7}});
  report("strain 400, N=16, tau_c=1e-3", c);
  expect_done_and_sensible(c);
  expect_offset_precise(c);
  expect_vy_momentum_conserved(c);
}
