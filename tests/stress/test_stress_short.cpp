// Numerical-stability stress suite, short form (issue 7): every case runs in seconds with a
// step cap (small N, small strain_equil/strain_sample) and runs in CI under the "stress" label.
// Each case either checks finite, physically sensible values (and the conservation laws that
// hold exactly), or a clean "failed" status with a diagnostic, or a ParameterError naming the key.

#include <random>

#include "fits/theory.hpp"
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

TEST(StressRestitution, NearlyElasticStillHeats) {
  // e = 0.9999: 1 − e² = 2e-4, so the collisions remove almost nothing of the shear's viscous
  // heating and T is far below its steady value (T* = T(1 − e²)/(γ̇σ)² ~ 0.25 here, against
  // ~5–10 at dissipative steady states): over the sampled strain T must rise. The last third of
  // the T series lies above the first, by more than 3 standard errors of the two thirds'
  // difference (their entries' scatter; adjacent entries are pooled samples, so correlated:
  // the margin is a floor, the rise is tens of per cent).
  const Case c = run_case(base({{"e", 0.9999}, {"strain_sample", 1.5}}));
  report("e=0.9999, strain 0.2 + 1.5", c);
  expect_done_and_sensible(c);
  const auto& T = c.final_state.T_series;
  ASSERT_GE(T.size(), 9u);
  const std::size_t third = T.size() / 3;
  auto mean_sd = [&](std::size_t from, std::size_t to, double& m, double& se) {
    m = 0;
    for (std::size_t k = from; k < to; ++k) m += T[k] / (to - from);
    double v = 0;
    for (std::size_t k = from; k < to; ++k) v += (T[k] - m) * (T[k] - m) / (to - from - 1);
    se = std::sqrt(v / (to - from));
  };
  double first, se_first, last, se_last;
  mean_sd(0, third, first, se_first);
  mean_sd(T.size() - third, T.size(), last, se_last);
  std::printf("STRESS e=0.9999: T first third %.4g +- %.2g, last third %.4g +- %.2g (%zu entries)\n", first, se_first, last,
              se_last, T.size());
  EXPECT_GT(last - first, 3 * std::hypot(se_first, se_last));
}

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
  // A dilute gas: few contacts at any time (Z ≪ 1) and P ≈ nT: P* = P/(nT) − 1 is the
  // collisional part alone, positive for repulsive disks and small (Enskog: ~0.1; the mono
  // case below checks the value).
  EXPECT_LT(mean_of(c.out.summary, "Z"), 0.5);
  EXPECT_GT(mean_of(c.out.summary, "P_star"), 0.0);
  EXPECT_LT(mean_of(c.out.summary, "P_star"), 0.3);
  expect_vy_momentum_conserved(c);
}

TEST(StressPhi, DiluteMonoMeetsEnskog) {
  // The dilute limit against theory: the collisional P* of a sheared dilute gas is the
  // inelastic Enskog value (1 + e) φ g4(φ) (DESIGN.md §3; Henderson's g2 and its φ³ term),
  // 0.1030 at φ = 0.05, e = 0.9, lowered by softness by about Z (as in NearRigidLimit). The
  // tolerance: 3 of the run's errors, plus 5 % for the Enskog closure itself in a gas at
  // e = 0.9 (non-Gaussian velocities, shear anisotropy).
  const double phi = 0.05, e = 0.9;
  const double enskog = jamflow::fits::theory::P4_star_inelastic(phi, e);
  const Case c = run_case({{"N", 256}, {"phi", phi}, {"dispersity", "mono"}, {"e", e}, {"tau_c", 1.11e-3},
                           {"strain_equil", 0.5}, {"strain_sample", 4.0}, {"seed", 7}});
  report("phi=0.05, mono, tau_c=1.11e-3", c);
  expect_done_and_sensible(c);
  const double P = mean_of(c.out.summary, "P_star"), dP = c.out.summary["P_star"]["err"].get<double>();
  const double Z = mean_of(c.out.summary, "Z");
  std::printf("STRESS dilute Enskog: P* %.4g +- %.2g, Enskog %.4g, (1 - Z) Enskog %.4g\n", P, dP, enskog,
              enskog * (1 - Z));
  EXPECT_NEAR(P, enskog * (1 - Z), 3 * dP + 0.05 * enskog);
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

namespace {
/// N = 64 equal disks (σ = 1) on an 8 × 8 grid at φ = 0.3 (spacing L/8 = 1.62, so no contact)
/// with peculiar velocities of temperature T0 (a gas: a lattice at rest never collides under
/// shear), Σ v = 0; then pair k, the two left disks of row k, is pushed together along x to an
/// overlap of overlaps[k] σ and set at rest. Returns the start and the overlapped ids.
FinalState grid_with_overlaps(const Derived& d, const std::vector<double>& overlaps, double T0,
                              std::vector<int>* ids) {
  FinalState s;
  s.L = d.L;
  const double a = d.L / 8;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, std::sqrt(T0));
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c) {
      s.x.push_back((c + 0.5) * a);
      s.y.push_back((r + 0.5) * a - d.L / 2);
      s.vx.push_back(gauss(rng));
      s.vy.push_back(gauss(rng));
      s.diameter.push_back(1.0);
    }
  for (std::size_t k = 0; k < overlaps.size(); ++k) {
    const int left = static_cast<int>(8 * k), right = left + 1;
    s.x[right] = s.x[left] + 1.0 - overlaps[k];
    s.vx[left] = s.vx[right] = s.vy[left] = s.vy[right] = 0;
    if (ids) ids->insert(ids->end(), {left, right});
  }
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < s.vx.size(); ++k) mx += s.vx[k], my += s.vy[k];
  for (std::size_t k = 0; k < s.vx.size(); ++k) s.vx[k] -= mx / 64, s.vy[k] -= my / 64;
  return s;
}

json overlapped_start() {
  return {{"N", 64},           {"phi", 0.3},          {"dispersity", "mono"}, {"e", 0.9},
          {"tau_c", 1e-2},     {"strain_equil", 0.0}, {"strain_sample", 2.0}, {"sample_every", 10},
          {"seed", 7}};
}

double largest_overlap(const FinalState& f) {
  // All pairs, nearest periodic image in x; y distances are small next to L here, and a
  // Lees–Edwards image pair across y would only shift x by the offset: checked too.
  double worst = 0;
  const std::size_t n = f.x.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (int iy = -1; iy <= 1; ++iy) {
        double dy = f.y[j] - f.y[i] + iy * f.L;
        double dx = f.x[j] - f.x[i] + iy * f.offset;
        dx -= f.L * std::round(dx / f.L);
        const double sigma = 0.5 * (f.diameter[i] + f.diameter[j]);
        worst = std::max(worst, 1.0 - std::hypot(dx, dy) / sigma);
      }
  return worst;
}
}  // namespace

TEST(StressOverlap, PlacedOverlapsBelowTheBoundArePushedApartAndDissipated) {
  // Eight pairs at 0.05 … 0.25 σ (under the 0.3 σ failure bound) in a gas at T0 = 1e-4 (the
  // sheared state's own T here), taken as they are: no overlap removal for a continuation
  // start. The springs push each pair apart and e = 0.9 dissipates in each later collision
  // what they stored, Σ k δ²/2 = 0.16, so the run must end done and sensible, every disk out of
  // the start's overlaps (the gas's own collisions, at relative speeds ~0.02, overlap by ~0.01 σ)
  // and Σ v_y kept.
  const Parameters p = parameters_from_json(overlapped_start());
  const Derived d = derive(p);
  std::vector<int> ids;
  const std::vector<double> overlaps = {0.05, 0.10, 0.15, 0.20, 0.25, 0.25, 0.25, 0.25};
  const FinalState start = grid_with_overlaps(d, overlaps, 1e-4, &ids);
  ASSERT_NEAR(largest_overlap(start), 0.25, 1e-12);
  const Case c = run_case(overlapped_start(), &start);
  report("placed overlaps 0.05-0.25", c);
  expect_done_and_sensible(c);
  expect_vy_momentum_conserved(c);
  EXPECT_LT(largest_overlap(c.final_state), 0.1) << "the start's overlaps were not pushed apart";
  // Energy: a disk's kinetic energy, T in 2D, cannot exceed what the springs released per
  // disk plus what the shear puts in at steady state (the same box prepared as usual, its T
  // the attractor); 3× that for the fluctuations of 64 disks. A runaway breaks this.
  double released = 0;  // Σ k δ²/2 per disk (k = 1, σ = 1)
  for (const double delta : overlaps) released += 0.5 * delta * delta / 64;
  const Case reference = run_case(overlapped_start());
  expect_done_and_sensible(reference);
  const double T = mean_of(c.out.summary, "T"), T_ref = mean_of(reference.out.summary, "T");
  std::printf("STRESS placed overlaps: T %.4g, prepared start %.4g, released energy per disk %.3g\n", T, T_ref,
              released);
  EXPECT_LT(T, released + 3 * T_ref);
}

TEST(StressOverlap, AnOverlapOfHalfADiameterFailsAtTheFirstStepNamingTheDisk) {
  // Beyond the 0.3 σ bound the start is not a state of this model: the run must stop at its
  // first step with "overlap", one of the two disks, and the overlap the first drift leaves:
  // each disk, at rest, moves F Δt²/2m = k δ Δt²/2m away, so δ(1 − k Δt²/m) = 0.48 σ.
  const Parameters p = parameters_from_json(overlapped_start());
  const Derived d = derive(p);
  std::vector<int> ids;
  const FinalState start = grid_with_overlaps(d, {0.5}, 1e-4, &ids);
  const Case c = run_case(overlapped_start(), &start);
  report("placed overlap 0.5", c);
  expect_clean_failure(c);
  const auto& f = c.out.summary["failure"];
  EXPECT_EQ(f["quantity"], "overlap");
  EXPECT_EQ(f["step"].get<long long>(), 1);
  const int particle = f["particle"].get<int>();
  EXPECT_TRUE(particle == ids[0] || particle == ids[1]) << f.dump();
  EXPECT_NEAR(f["value"].get<double>(), 0.5 * (1 - 0.2 * 0.2), 1e-12);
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
  // The final state is written boxed (DESIGN.md §6): x in [0, L), y in [−L/2, L/2).
  for (std::size_t k = 0; k < c.final_state.x.size(); ++k) {
    EXPECT_TRUE(std::isfinite(c.final_state.x[k]) && std::isfinite(c.final_state.y[k]));
    EXPECT_GE(c.final_state.x[k], 0);
    EXPECT_LT(c.final_state.x[k], c.d.L);
    EXPECT_GE(c.final_state.y[k], -c.d.L / 2);
    EXPECT_LT(c.final_state.y[k], c.d.L / 2);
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
  if (c.out.status == RunStatus::done) {
    EXPECT_GT(mean_of(c.out.summary, "shear_stress"), 0);
    expect_vy_momentum_conserved(c);
  }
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
