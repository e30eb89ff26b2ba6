// Numerical-stability stress suite, short form (issue 7): every case runs in seconds with a
// step cap (small N, small strain_equil/strain_sample) and runs in CI under the "stress" label.
// Each case either checks finite, physically sensible values (and the conservation laws that
// hold exactly), or a clean "failed" status with a diagnostic, or a ParameterError naming the key.

#include "stress_support.hpp"

using namespace stress;

namespace {

/// A dense bidisperse state point, sheared briefly: the base of most cases.
json base(json extra = json::object()) {
  json j = {{"N", 128},          {"phi", 0.80},         {"e", 0.9},           {"tau_c", 1e-2},
            {"dispersity", "bi"}, {"strain_equil", 0.2}, {"strain_sample", 0.5}, {"sample_every", 10},
            {"seed", 7}};
  j.update(extra);
  return j;
}

void expect_refused(const json& j, const std::string& key) {
  try {
    parameters_from_json(j);
    ADD_FAILURE() << "accepted: " << j.dump();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key, key) << e.what();
    EXPECT_FALSE(e.value.empty());
  }
}

}  // namespace

// --- τ_c*: very stiff and very soft ---------------------------------------------------------

TEST(StressTauC, VeryStiff_1_11e_6_ShortStrainWithStepCap) {
  // γ̇ ≈ 5e-7, so a strain of 1e-3 is ~1e4 steps: the cap. Values must be finite, and the
  // near-rigid state has almost all its pressure from contacts (P > 0).
  const Case c = run_case(base({{"N", 256}, {"tau_c", 1.11e-6}, {"strain_equil", 0.0}, {"strain_sample", 1e-3}}));
  report("tau_c=1.11e-6", c);
  expect_done_and_sensible(c);
  EXPECT_LE(c.out.summary["steps"].get<long long>(), 10100);
  expect_vy_momentum_conserved(c);
}

TEST(StressTauC, VerySoft_1e_2) {
  const Case c = run_case(base({{"tau_c", 1e-2}, {"strain_equil", 1.0}, {"strain_sample", 2.0}}));
  report("tau_c=1e-2", c);
  expect_done_and_sensible(c);
  // Sheared flow of repulsive disks dissipates: positive shear stress and viscosity.
  EXPECT_GT(mean_of(c.out.summary, "shear_stress"), 0);
  EXPECT_GT(mean_of(c.out.summary, "eta_star"), 0);
  expect_vy_momentum_conserved(c);
}

// --- restitution -----------------------------------------------------------------------------

class StressRestitution : public ::testing::TestWithParam<double> {};

TEST_P(StressRestitution, FiniteAndSensible) {
  const Case c = run_case(base({{"e", GetParam()}}));
  report(("e=" + std::to_string(GetParam())).c_str(), c);
  expect_done_and_sensible(c);
  EXPECT_GT(mean_of(c.out.summary, "T_star"), 0) << "1 - e^2 > 0: T* > 0";
  expect_vy_momentum_conserved(c);
}
INSTANTIATE_TEST_SUITE_P(E, StressRestitution, ::testing::Values(0.05, 0.1, 0.9999),
                         [](const auto& info) {
                           std::string s = std::to_string(info.param);
                           for (char& ch : s) if (ch == '.') ch = '_';
                           return "e_" + s;
                         });

TEST(StressRestitution, ExactlyElasticHeatsUpWithoutDissipation) {
  // e = 1: ζ = 0, nothing removes the viscous heating of the shear, so T grows without a
  // steady state, and T* = T (1 − e²)/(m γ̇² s0²) is exactly 0. Documented outcome: the run
  // stays finite (or fails cleanly on the temperature runaway check); T exceeds the T of the
  // same run at e = 0.9, which has a dissipative steady state.
  const json j = base({{"N", 64}, {"strain_equil", 0.0}, {"strain_sample", 3.0}});
  json elastic = j;
  elastic["e"] = 1.0;
  const Case c1 = run_case(elastic);
  expect_done_or_clean_failure(c1);
  report("e=1", c1);
  if (c1.out.status == RunStatus::failed) {
    // The runaway ends on whichever check trips first: T > 1 or an overlap > 0.3 σ_ij.
    const std::string q = c1.out.summary["failure"]["quantity"];
    EXPECT_TRUE(q == "temperature" || q == "overlap") << q;
    return;
  }
  EXPECT_EQ(mean_of(c1.out.summary, "T_star"), 0.0);
  EXPECT_EQ(c1.d.zeta, 0.0);
  const Case c09 = run_case(j);
  expect_done_and_sensible(c09);
  EXPECT_GT(mean_of(c1.out.summary, "T"), mean_of(c09.out.summary, "T"));
  expect_vy_momentum_conserved(c1);
}

// --- area fraction ---------------------------------------------------------------------------

TEST(StressPhi, Dilute_0_05) {
  const Case c = run_case(base({{"N", 64}, {"phi", 0.05}, {"strain_equil", 0.5}, {"strain_sample", 1.0}}));
  report("phi=0.05", c);
  expect_done_and_sensible(c);
  // A dilute gas: few contacts at any time (Z ≪ 1) and P ≈ nT (P* small, > −1).
  EXPECT_LT(mean_of(c.out.summary, "Z"), 0.5);
  EXPECT_GT(mean_of(c.out.summary, "P_star"), -1.0);
  expect_vy_momentum_conserved(c);
}

TEST(StressPhi, AboveJamming_0_90) {
  const Case c = run_case(base({{"phi", 0.90}}));
  report("phi=0.90", c);
  expect_done_and_sensible(c);
  // Above φ_J ≈ 0.84 the packing is a connected network: Z near or above isostatic Z = 4
  // (rattlers lower the per-particle mean a little).
  EXPECT_GT(mean_of(c.out.summary, "Z"), 3.0);
  expect_vy_momentum_conserved(c);
}

TEST(StressPhi, FarAboveJamming_0_95) {
  const Case c = run_case(base({{"phi", 0.95}}));
  expect_done_or_clean_failure(c);
  if (c.out.status == RunStatus::done) {
    EXPECT_GT(mean_of(c.out.summary, "Z"), 4.0);
    expect_vy_momentum_conserved(c);
  }
  report("phi=0.95", c);
}

// --- large overlaps --------------------------------------------------------------------------

TEST(StressOverlap, HotDenseStartUpToHalfADiameter) {
  // A relative normal speed v gives a peak overlap ≈ v / sqrt(2k/m); initial T = 0.25 makes
  // head-on overlaps of 0.5 σ common. The engine must finish with finite values or stop on
  // its overlap check (> 0.3 σ_ij) naming the particle, never go on silently.
  const Case c = run_case(base({{"phi", 0.90}, {"initial_temperature", 0.25}, {"strain_equil", 0.0}}));
  expect_done_or_clean_failure(c);
  report("hot start", c);
  if (c.out.status == RunStatus::failed) {
    EXPECT_TRUE(c.out.summary["failure"]["quantity"] == "overlap" ||
                c.out.summary["failure"]["quantity"] == "temperature")
        << c.out.summary["failure"].dump();
  }
}

// --- system size -----------------------------------------------------------------------------

TEST(StressN, TwoParticles) {
  // The smallest box the engine accepts: L = sqrt(2 π/4 / 0.05) = 5.6 > 2 (σ + skin).
  const Case c = run_case({{"N", 2}, {"phi", 0.05}, {"dispersity", "mono"}, {"e", 0.9}, {"tau_c", 1e-2},
                           {"strain_equil", 0.5}, {"strain_sample", 2.0}, {"seed", 3}});
  report("N=2", c);
  expect_done_and_sensible(c);
  expect_vy_momentum_conserved(c);
  expect_offset_precise(c);
}

// --- Lees–Edwards offset over a large strain --------------------------------------------------

namespace {
/// Strain 1000 at τ_c* = 1e-2: ~1.1e6 steps, the offset wraps ~1000 times. It must stay in
/// [0, L), equal γ̇ L t mod L to round-off, and the summary's strain equal γ̇ Δt × steps.
void check_long_strain(const Case& c) {
  expect_done_and_sensible(c);
  EXPECT_NEAR(c.out.summary["strain"].get<double>(), 1000.0, c.d.gamma_dot * c.p.dt * 1.0001);
  expect_offset_precise(c);
  expect_vy_momentum_conserved(c);
  for (std::size_t k = 0; k < c.final_state.x.size(); ++k) {
    EXPECT_TRUE(std::isfinite(c.final_state.x[k]) && std::isfinite(c.final_state.y[k]));
    EXPECT_LE(std::abs(c.final_state.y[k]), c.d.L);
  }
}
json long_strain(int N) {
  return {{"N", N}, {"phi", 0.3}, {"dispersity", "mono"}, {"e", 0.9}, {"tau_c", 1e-2}, {"strain_equil", 0.0},
          {"strain_sample", 1000.0}, {"sample_every", 100}, {"seed", 7}};
}
}  // namespace

TEST(StressLeesEdwards, Strain1000OffsetStaysInBoxAndPrecise) {
  const Case c = run_case(long_strain(64));  // L = 12.9
  report("strain 1000, N=64", c);
  check_long_strain(c);
}

TEST(StressLeesEdwards, Strain1000SmallBox) {
  // N = 16 at φ = 0.3: L = 6.47, about 5 contact ranges. The sheared gas has T ≈ 8e-5
  // (thermal speed ≈ 0.009, relative Lees–Edwards speed γ̇L ≈ 0.03), so a 0.3 σ overlap
  // (a head-on speed of 0.42) cannot arise from the dynamics: an "overlap" failure here means
  // a contact was missed for many steps. (Engine 4a183b2b69f0 failed here at strain 86: a pair
  // whose nearest image was two boxes away in x was aliased; fixed by commit 5ccd27c.)
  const Case c = run_case(long_strain(16));
  report("strain 1000, N=16", c);
  check_long_strain(c);
}

// --- time step at and beyond the stability limit ----------------------------------------------

TEST(StressDt, AtLimitRefused) {
  const Parameters p = parameters_from_json(base());
  const double limit = derive(p).t_c / 5;
  expect_refused(base({{"dt", limit}}), "dt");
}

TEST(StressDt, BeyondLimitRefused) {
  for (double dt : {0.45, 0.5, 1.0, 10.0, 1e300}) expect_refused(base({{"dt", dt}}), "dt");
  expect_refused(base({{"dt", 0.0}}), "dt");
  expect_refused(base({{"dt", -0.1}}), "dt");
  // The limit follows e: at e = 0.05 the contact is longer (t_c = 3.07), at e = 1 shorter.
  expect_refused(base({{"e", 1.0}, {"dt", 0.45}}), "dt");
}

TEST(StressDt, JustBelowLimitRunsOrFailsLoudly) {
  for (double e : {0.9, 0.05}) {
    json j = base({{"e", e}});
    const double limit = derive(parameters_from_json(j)).t_c / 5;
    j["dt"] = std::nextafter(limit, 0.0);
    const Case c = run_case(j);
    report(e == 0.9 ? "dt just below t_c/5, e=0.9" : "dt just below t_c/5, e=0.05", c);
    expect_done_or_clean_failure(c);
    if (c.out.status == RunStatus::done) {
      EXPECT_TRUE(std::isfinite(mean_of(c.out.summary, "P_star")));
    }
  }
}

// --- bidisperse 1:10 -------------------------------------------------------------------------

TEST(StressSizeRatio, OneToTen) {
  const Case c = run_case(base({{"N", 256}, {"size_ratio", 0.1}}));
  report("size_ratio=0.1", c);
  expect_done_or_clean_failure(c);
  EXPECT_EQ(c.d.N_small, 205);
  if (c.out.status == RunStatus::done) expect_vy_momentum_conserved(c);
}

// --- invalid input names its key --------------------------------------------------------------

TEST(StressRefusal, OutOfRangePhysicsNamesTheKey) {
  for (double v : {0.0, 1.0, 1.2, -0.1}) expect_refused(base({{"phi", v}}), "phi");
  for (double v : {0.0, 1.0000001, -0.5}) expect_refused(base({{"e", v}}), "e");
  for (double v : {0.0, -1e-6, 2.0}) expect_refused(base({{"tau_c", v}}), "tau_c");
  for (double v : {0.0, 1.5}) expect_refused(base({{"size_ratio", v}}), "size_ratio");
  expect_refused(base({{"N", 1}}), "N");
  // Two disks cannot fill a box that holds the contact range plus skin at φ = 0.9.
  expect_refused(base({{"N", 2}, {"phi", 0.9}}), "N");
  expect_refused(base({{"strain_sample", 0.0}}), "strain_sample");
}
