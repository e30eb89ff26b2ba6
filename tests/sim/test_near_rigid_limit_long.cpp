// The near-rigid limit (issue 3): monodisperse disks at φ = 0.3, e = 0.99 approach the
// inelastic Enskog pressure (1+e) φ g4(φ) (DESIGN.md §3) as τ_c* → 0; softness lowers P* by
// about Z (a few per cent) at τ_c* = 1.11e-3, and at τ_c* = 1.11e-4 it is within 2%.
// Ten times the steps per strain (~5 s of CPU at φ = 0.3), still in CI.

#include "near_rigid.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::enskog_pressure;
using jamflow::sim::testing::near_rigid;

TEST(NearRigidLimitLong, StifferDisksReachEnskogWithinTwoPercent) {
  const double enskog = enskog_pressure(0.3, 0.99);
  const auto s = near_rigid(1.11e-4, 2048, 6.0);
  const double P = s["P_star"]["mean"], dP = s["P_star"]["err"];
  EXPECT_NEAR(P, enskog, 0.02 * enskog) << "P* = " << P << " ± " << dP;
  EXPECT_LT(dP, 0.007 * enskog);  // the 2% statement needs a resolving error bar
  EXPECT_NEAR(s["Z"]["mean"].get<double>() / s["tau_cE_star"]["mean"].get<double>(), 1.0, 0.15);
}
