// Parameters (DESIGN.md §6): defaults, validation naming key and value, round trip, derive.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/engine.hpp"

using namespace jamflow::sim;
using nlohmann::json;

namespace {

/// Expects a ParameterError naming `key` and containing `value` in its message.
void expect_refused(const json& j, const std::string& key, const std::string& value) {
  try {
    parameters_from_json(j);
    ADD_FAILURE() << "accepted " << j.dump();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key, key) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Parameters, DefaultsRoundTripThroughJson) {
  const Parameters p = parameters_from_json(json::object());
  const json j = parameters_to_json(p);
  for (const auto& key : parameter_keys())
    if (key != "predecessor") {
      EXPECT_TRUE(j.contains(key)) << key;
    }
  EXPECT_FALSE(j.contains("predecessor"));
  EXPECT_EQ(j["initial_temperature"], "auto");
  EXPECT_EQ(parameters_to_json(parameters_from_json(j)), j);
}

TEST(Parameters, RefusesBadValuesNamingKeyAndValue) {
  expect_refused({{"phi", 1.2}}, "phi", "1.2");
  expect_refused({{"phi", 0}}, "phi", "0");
  expect_refused({{"phi", 1.0}}, "phi", "1.0");
  expect_refused({{"e", 0}}, "e", "0");
  expect_refused({{"e", 1.01}}, "e", "1.01");
  expect_refused({{"tau_c", -1e-3}}, "tau_c", "-0.001");
  expect_refused({{"N", 1}}, "N", "1");
  expect_refused({{"N", 2.5}}, "N", "2.5");
  expect_refused({{"N", "many"}}, "N", "many");
  expect_refused({{"dt", 0.5}}, "dt", "0.5");  // t_c/5 = 0.444 at e = 0.9
  expect_refused({{"dispersity", "poly"}}, "dispersity", "poly");
  expect_refused({{"measure", {"stress", "pressure"}}}, "measure", "pressure");
  expect_refused({{"restitution_calibration", "exact"}}, "restitution_calibration", "exact");
  expect_refused({{"initial_temperature", -1}}, "initial_temperature", "-1");
  expect_refused({{"seed", -3}}, "seed", "-3");
  expect_refused({{"phy", 0.8}}, "phy", "0.8");
}

TEST(Parameters, UnknownKeySuggestsTheNearestOne) {
  try {
    parameters_from_json({{"strain_sampel", 3}});
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("strain_sample"), std::string::npos) << e.what();
  }
}

TEST(Parameters, MeasureListIsCanonical) {
  const Parameters a = parameters_from_json({{"measure", {"contacts", "stress", "contacts"}}});
  EXPECT_EQ(a.measure, (std::vector<std::string>{"stress", "contacts"}));
}

TEST(Parameters, TimeStepBoundFollowsTheContactTime) {
  // At e = 0.1, t_c = 2.754 so t_c/5 = 0.551: dt = 0.5 is fine there but not at e = 0.9.
  EXPECT_NO_THROW(parameters_from_json({{"e", 0.1}, {"dt", 0.5}}));
  expect_refused({{"e", 0.9}, {"dt", 0.5}}, "dt", "0.5");
}

TEST(Derive, DampingContactTimeAndShearRate) {
  // DESIGN.md §1: at e = 0.1, t_c = 2.754 and τ_c* = 1.11e-3 is γ̇ = 4.03e-4.
  const Derived d = derive(parameters_from_json({{"e", 0.1}, {"tau_c", 1.11e-3}}));
  EXPECT_NEAR(d.t_c, 2.754, 5e-4);
  EXPECT_NEAR(d.gamma_dot, 4.03e-4, 5e-7);
  EXPECT_DOUBLE_EQ(d.gamma_dot, 1.11e-3 / d.t_c);
  EXPECT_NEAR(std::exp(-d.zeta * d.t_c), 0.1, 1e-12);  // e = exp(−ζ t_c)
  // e → 1: t_c → π/√2 = 2.2214.
  EXPECT_NEAR(derive(parameters_from_json({{"e", 1.0}})).t_c, std::numbers::pi / std::sqrt(2.0), 1e-12);
}

TEST(Derive, BoxSideGivesTheAreaFraction) {
  const Parameters p = parameters_from_json({{"N", 1000}, {"phi", 0.82}, {"dispersity", "bi"}});
  const Derived d = derive(p);
  EXPECT_EQ(d.N_small, 800);
  const double area = std::numbers::pi / 4 * (800 * 0.25 + 200 * 1.0);
  EXPECT_NEAR(area / (d.L * d.L), 0.82, 1e-12);
  EXPECT_EQ(derive(parameters_from_json({{"dispersity", "mono"}})).N_small, 0);
}

TEST(Derive, DiscreteCalibrationRaisesTheDampingAtLargeSteps) {
  // At Δt = 0.2 the integrator's restitution at e = 0.1 is ~0.07 (too dissipative): the
  // calibrated ζ must be smaller than the nominal one.
  const Derived nominal = derive(parameters_from_json({{"e", 0.1}}));
  const Derived calibrated = derive(parameters_from_json({{"e", 0.1}, {"restitution_calibration", "discrete"}}));
  EXPECT_LT(calibrated.zeta, nominal.zeta);
  EXPECT_DOUBLE_EQ(calibrated.gamma_dot, nominal.gamma_dot);
}

TEST(EngineVersion, IsNotEmpty) { EXPECT_NE(engine_version().find("jamflow-sim"), std::string::npos); }
