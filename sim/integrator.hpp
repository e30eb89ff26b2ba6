#pragma once
// Velocity Verlet with the dashpot evaluated at the half-step velocity (as LAMMPS' fix nve
// does; positions identical to the leap-frog of the paper). First order in the dissipation:
// the discrete restitution depends on Δt and on where in a step a contact begins.

#include "sim/contact_law.hpp"
#include "sim/pair_forces.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

/// One step: half kick, drift (with the non-affine displacement for the list criterion), the
/// Lees–Edwards offset advanced by γ̇ L Δt, re-entry through the sheared boundary, list rebuild
/// if needed, forces at the new positions, second half kick.
PairSums velocity_verlet_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track);

/// Forces at the current state (start of a run, or after the state was changed by hand).
PairSums initial_forces(State& s, const SpringDashpot& law, bool track);

}  // namespace jamflow::sim
