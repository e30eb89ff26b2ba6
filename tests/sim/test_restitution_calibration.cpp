// restitution_calibration "discrete" for e → 1 (bench/study/restitution_vs_dt found the old
// 32-phase quadrature off by −2.5 % in 1 − e at e = 0.9999, Δt = 0.2 and −11 % at Δt = 0.4), and
// the refusal of uncalibrated runs whose collisions gain energy on average.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/contact_law.hpp"
#include "sim/engine.hpp"
#include "sim/restitution_calibration.hpp"

using namespace jamflow::sim;
using nlohmann::json;

// The calibrated ζ, checked with an independent, finer quadrature (8192 phases: converged to
// < 2e-6 in ē per restitution_vs_dt): |Δ(1 − e)| / (1 − e) < 0.5 % for e up to 0.9999 at every
// Δt below t_c/5 that the study uses.
TEST(RestitutionCalibration, PhaseAveragedRestitutionHitsEWithinHalfAPercentOfOneMinusE) {
  for (const double e : {0.1, 0.9, 0.99, 0.999, 0.9999})
    for (const double dt : {0.02, 0.1, 0.2, 0.3, 0.4}) {
      const double zeta = calibrated_damping(e, dt);
      const double mean = phase_averaged_collision(zeta, dt, 8192).restitution;
      EXPECT_LT(std::abs((1 - mean) - (1 - e)) / (1 - e), 0.005) << "e " << e << " dt " << dt << " mean " << mean;
    }
}

// The uncalibrated means against the study's measured table (restitution_vs_dt.csv, 1024 phases;
// the quadratures differ by < 2e-6).
TEST(RestitutionCalibration, UncalibratedMeansMatchTheMeasuredTable) {
  EXPECT_NEAR(uncalibrated_mean_restitution(0.9999, 0.2), 0.9999038, 2e-6);
  EXPECT_NEAR(uncalibrated_mean_restitution(0.9999, 0.3), 1.0001196, 2e-6);
  EXPECT_NEAR(uncalibrated_mean_restitution(0.9999, 0.4), 1.0007671, 2e-6);
  EXPECT_NEAR(uncalibrated_mean_restitution(0.99, 0.4), 0.9909891, 2e-6);
  EXPECT_NEAR(uncalibrated_mean_restitution(0.1, 0.2), 0.0698, 1e-4);
}

// Mean restitution ≥ 1 without calibration: exit-2 material, naming dt, e and the way out.
TEST(RestitutionCalibration, RefusesUncalibratedRunsThatGainEnergy) {
  for (const double dt : {0.3, 0.4}) {
    try {
      parameters_from_json({{"e", 0.9999}, {"dt", dt}});
      ADD_FAILURE() << "accepted dt " << dt;
    } catch (const ParameterError& err) {
      const std::string what = err.what();
      EXPECT_EQ(err.key, "dt") << what;
      EXPECT_NE(what.find("e = 0.9999"), std::string::npos) << what;
      EXPECT_NE(what.find("discrete"), std::string::npos) << what;
    }
    // Calibrated, the same point is fine.
    EXPECT_NO_THROW(parameters_from_json({{"e", 0.9999}, {"dt", dt}, {"restitution_calibration", "discrete"}}));
  }
  EXPECT_NO_THROW(parameters_from_json({{"e", 0.9999}, {"dt", 0.2}}));  // ē = 0.9999038 < 1
  EXPECT_NO_THROW(parameters_from_json({{"e", 0.99}, {"dt", 0.4}}));
  EXPECT_NO_THROW(parameters_from_json({{"e", 1.0}, {"dt", 0.4}}));  // elastic: nothing to dissipate
}
