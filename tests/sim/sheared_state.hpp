#pragma once
// A prepared state under a strong shear, for tests that step it and compare trajectories.

#include "sim/engine.hpp"
#include "sim/integrator.hpp"
#include "sim/preparation.hpp"

namespace jamflow::sim::testing {

/// N = 900 bidisperse disks at φ = 0.82, prepared, then sheared at γ̇ = 1e-2 (frequent
/// rebuilds and, within 700 steps of Δt = 0.2, a wrap of the offset: γ̇ Δt 700 > 1), with
/// the forces of `law` (contacts tracked) evaluated.
inline State strongly_sheared_state(const SpringDashpot& law) {
  const Parameters p = parameters_from_json({{"N", 900}, {"phi", 0.82}});
  long long prep = 0;
  State s = prepare_state(p, derive(p), 1e-4, prep);
  impose_shear_profile(s, 1e-2 - s.gamma_dot);
  s.gamma_dot = 1e-2;
  initial_forces(s, law, true);
  return s;
}

}  // namespace jamflow::sim::testing
