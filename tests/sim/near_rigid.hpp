#pragma once
// Shared by the near-rigid-limit suites: the inelastic Enskog pressure and the run.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/engine.hpp"

namespace jamflow::sim::testing {

inline double enskog_pressure(double phi, double e) {
  const double g2 = (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi));              // Henderson
  const double g4 = g2 - (phi * phi * phi / 16) / (8 * std::pow(1 - phi, 4));  // eq. g4
  return (1 + e) * phi * g4;
}

inline nlohmann::json near_rigid(double tau_c, int N, double strain_sample) {
  // Started at the kinetic-theory temperature ("auto"), so the transient is short; P* is an
  // equation of state and hardly depends on the temperature's slow relaxation anyway.
  const Parameters p = parameters_from_json({{"N", N}, {"phi", 0.3}, {"e", 0.99}, {"dispersity", "mono"},
                                             {"tau_c", tau_c}, {"strain_equil", 1.0},
                                             {"strain_sample", strain_sample}, {"seed", 3}});
  const RunOutcome r = run(p);
  EXPECT_EQ(r.status, RunStatus::done);
  return r.summary;
}

}  // namespace jamflow::sim::testing
