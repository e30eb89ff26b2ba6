// The near-rigid limit (issue 3): monodisperse disks at φ = 0.3, e = 0.99 approach the
// inelastic Enskog pressure (1+e) φ g4(φ) (DESIGN.md §3) as τ_c* → 0; softness lowers P* by
// about Z (a few per cent) at τ_c* = 1.11e-3. And Z ≈ τ_cE* (appendix A).

#include "near_rigid.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::enskog_pressure;
using jamflow::sim::testing::near_rigid;

TEST(NearRigidLimit, SoftnessLowersThePressureBelowEnskog) {
  const double enskog = enskog_pressure(0.3, 0.99);  // 1.0579
  const auto s = near_rigid(1.11e-3, 2048, 6.0);
  const double P = s["P_star"]["mean"], dP = s["P_star"]["err"], Z = s["Z"]["mean"];
  // Statistical tolerance: 2 standard errors (~0.8%) must separate it from Enskog.
  EXPECT_LT(P + 2 * dP, enskog) << "P* = " << P << " ± " << dP;
  // ... and by about Z: P* ≈ enskog (1 − Z), within 3 errors plus 1% for the
  // approximation itself.
  EXPECT_NEAR(P, enskog * (1 - Z), 3 * dP + 0.01 * enskog);
  // Appendix A: the contact number equals the fraction of time in contact, τ_cE* = t_c / t_E.
  EXPECT_NEAR(s["Z"]["mean"].get<double>() / s["tau_cE_star"]["mean"].get<double>(), 1.0, 0.15);
}
