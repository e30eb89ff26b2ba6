#pragma once
// Overlap removal of the preparation protocol (paper section 3.3): the random placement at
// the target φ is relaxed to a state without overlaps (below jamming) or to a nearby energy
// minimum (above it) before any dynamics. Internal to sim/.

#include "sim/state.hpp"

namespace jamflow::sim {

/// The elastic energy Σ_contacts (σ_ij − r_ij)²/2 of the state (k = 1), over the list's pairs.
double elastic_energy(const State& s);

/// Elastic energy per particle below which overlaps count as removed (overlaps ~1e-5 σ, far
/// below the thermal ones of the elastic equilibration that follows).
inline constexpr double energy_per_particle_goal = 1e-10;

struct OverlapRemoval {
  long long iterations = 0;        ///< force evaluations spent (each counts as a step)
  double energy_per_particle = 0;  ///< elastic energy per particle at the end
  /// Below the goal (false: it stalled above jamming, or reached the cap).
  bool converged() const { return energy_per_particle < energy_per_particle_goal; }
};
/// No run spends more force evaluations than this on it.
inline constexpr long long overlap_removal_cap = 20000;

/// FIRE (Bitzek et al., PRL 97, 170201 (2006), with the corrections of FIRE 2.0, Guénolé et
/// al., Comput. Mater. Sci. 175, 109584 (2020)) on the elastic energy, unit masses, every
/// displacement capped at 0.05 σ0 per iteration (random placement overlaps by up to a
/// diameter). Stops at energy_per_particle_goal, when the energy falls by less than 2 % over
/// 300 iterations (above jamming the overlaps cannot vanish), or at the cap. Leaves the
/// velocities zero. Deterministic: a function of the state only.
OverlapRemoval remove_overlaps(State& s);

}  // namespace jamflow::sim
