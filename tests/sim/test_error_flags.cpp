// The engine's `<obs>_err_converged` summary flags and the adaptive stop's refusal to stop on
// an unconverged error. Mono φ = 0.5, e = 0.99: T relaxes over strains of order 1–3
// (bench/study), so a sampled strain of 1 cannot resolve its correlation time.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/engine.hpp"

using namespace jamflow::sim;

namespace {

const char* const observables[] = {"P_star", "eta_star", "T", "T_star", "Z", "pressure", "shear_stress",
                                   "viscosity", "omega", "collision_rate", "tau_E_star", "tau_cE_star",
                                   "tau_omega_star", "tau_c_omega_star"};
const char* const headline[] = {"P_star", "eta_star", "T", "Z", "collision_rate"};

nlohmann::json mono(const nlohmann::json& extra) {
  nlohmann::json j = {{"N", 256}, {"phi", 0.5}, {"e", 0.99}, {"dispersity", "mono"}, {"strain_equil", 1}};
  j.update(extra);
  return run(parameters_from_json(j)).summary;
}

}  // namespace

TEST(ErrorFlags, EveryObservableHasItsFlagAndShortMonoTIsUnconverged) {
  const nlohmann::json s = mono({{"strain_sample", 1}});
  for (const char* o : observables) {
    ASSERT_TRUE(s.contains(std::string(o) + "_err_converged")) << o;
    EXPECT_TRUE(s[std::string(o) + "_err_converged"].is_boolean()) << o;
    EXPECT_GT(s[o]["err"].get<double>(), 0) << o;
  }
  EXPECT_FALSE(s["T_err_converged"].get<bool>());
  EXPECT_EQ(s["T_err_converged"], s["T_star_err_converged"]);
}

// The stop rule: the run may end before strain_max only when every headline error is below the
// target AND converged; otherwise it samples up to strain_max.
TEST(ErrorFlags, AdaptiveStopNeverStopsOnAnUnconvergedError) {
  for (const double target : {0.05, 0.2}) {
    const nlohmann::json s = mono({{"strain_sample", 0.5}, {"strain_max", 2}, {"target_rel_error", target}});
    const double sampled = s["strain_sampled"].get<double>();
    bool all_converged = true;
    for (const char* o : headline) all_converged = all_converged && s[std::string(o) + "_err_converged"].get<bool>();
    if (sampled < 2 - 1e-3) {  // stopped early
      EXPECT_TRUE(all_converged) << "stopped at strain " << sampled << " on an unconverged error";
      for (const char* o : headline)
        EXPECT_LE(std::abs(s[o]["err"].get<double>() / s[o]["mean"].get<double>()), target) << o;
    } else {
      EXPECT_NEAR(sampled, 2.0, 1e-3);
    }
    if (!all_converged) {
      EXPECT_NEAR(sampled, 2.0, 1e-3) << target;
    }
  }
}
