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

// The stop rule (block_average.hpp, stop_min_span; revision 5): the run may end before
// strain_max only when each headline error, over the prefixes of the last doubling of its
// series, is below the target, each prefix spans >= 30 of its own (Gamma-method) tau_int
// estimates and tau_int grew by at most 1.6x over the doubling. Mono T's tau_int
// is a strain of ~1.5-4 (bench/study/correlation, N = 2401), so a sampled strain of 2 never
// qualifies, however loose the target.
TEST(ErrorFlags, AdaptiveStopNeverStopsOnASeriesOfAFewCorrelationTimes) {
  for (const double target : {0.05, 0.2}) {
    const nlohmann::json s = mono({{"strain_sample", 0.5}, {"strain_max", 2}, {"target_rel_error", target}});
    EXPECT_NEAR(s["strain_sampled"].get<double>(), 2.0, 1e-3) << target;
    // The summary says why: T's series spans fewer than 30 of its τ_int (a strain of 2 against
    // τ_int ~1.5–4: at most a few), the same test the stop applied.
    EXPECT_FALSE(s["T_err_resolved"].get<bool>()) << target;
    EXPECT_LT(s["T_correlation_times"].get<double>(), 30) << target;
    // P* and η* are ratios with ⟨T⟩: however many of their own τ_int they span (thousands
    // here), they are not resolved without T.
    EXPECT_GE(s["P_star_correlation_times"].get<double>(), 30) << target;
    EXPECT_FALSE(s["P_star_err_resolved"].get<bool>()) << target;
    EXPECT_FALSE(s["eta_star_err_resolved"].get<bool>()) << target;
  }
}

// Where the correlations are short (bidisperse phi = 0.80: tau_int of a strain ~0.25, so 64 of
// them within strain 16) the stop fires before strain_max with every headline error at or below the target (the
// prefix average may pass while the full series' own error is a little above it: bound 1.3x).
// Measured: stopped at strain 9.49 of 40 (revision 5: 13.48, revision 4: 16.48 — each a new
// preparation or rule), errors 1.6 % (P*) … 2.7 % (Z) against 3 %.
TEST(ErrorFlags, AdaptiveStopFiresWhereCorrelationsAreShort) {
  const nlohmann::json s = run(parameters_from_json({{"N", 256}, {"phi", 0.80}, {"e", 0.9}, {"dispersity", "bi"},
                                                     {"strain_equil", 1}, {"strain_sample", 0.5}, {"strain_max", 40},
                                                     {"target_rel_error", 0.03}})).summary;
  const double sampled = s["strain_sampled"].get<double>();
  EXPECT_LT(sampled, 40 - 1e-3);
  for (const char* o : headline) EXPECT_LE(std::abs(s[o]["err"].get<double>() / s[o]["mean"].get<double>()), 1.3 * 0.03) << o;
  // A stop needs every headline series resolved, and the summary's flags read the same series
  // with the same rule: all true, each spanning ≥ 30 of its τ_int.
  for (const char* o : headline) {
    EXPECT_TRUE(s[std::string(o) + "_err_resolved"].get<bool>()) << o;
    EXPECT_GE(s[std::string(o) + "_correlation_times"].get<double>(), 30) << o;
  }
}

// Every headline observable (and T*, which is T's series) carries its span and resolved flag;
// observables not measured carry none.
TEST(ErrorFlags, HeadlinesCarryTheirResolutionOnlyWhenMeasured) {
  const nlohmann::json s = mono({{"strain_sample", 1}});
  for (const char* o : {"P_star", "eta_star", "T", "T_star", "Z", "collision_rate"}) {
    ASSERT_TRUE(s.contains(std::string(o) + "_err_resolved")) << o;
    EXPECT_GE(s[std::string(o) + "_correlation_times"].get<double>(), 0) << o;
  }
  EXPECT_EQ(s["T_correlation_times"], s["T_star_correlation_times"]);
  // Stress without `temperature`: no T headline, yet P* is a ratio with ⟨T⟩ and stays
  // unresolved while T's (unreported) series is.
  const nlohmann::json st = mono({{"strain_sample", 1}, {"measure", {"stress"}}});
  EXPECT_FALSE(st.contains("T_err_resolved"));
  EXPECT_GE(st["P_star_correlation_times"].get<double>(), 30);
  EXPECT_FALSE(st["P_star_err_resolved"].get<bool>());
  const nlohmann::json t = mono({{"strain_sample", 1}, {"measure", {"temperature"}}});
  EXPECT_TRUE(t.contains("T_err_resolved"));
  for (const char* o : {"P_star", "eta_star", "Z", "collision_rate"}) EXPECT_FALSE(t.contains(std::string(o) + "_err_resolved")) << o;
}
