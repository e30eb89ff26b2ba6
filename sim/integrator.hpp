#pragma once
// Velocity Verlet with the dashpot evaluated at the half-step velocity (as LAMMPS' fix nve
// does; positions identical to the leap-frog of the paper). First order in the dissipation:
// the discrete restitution depends on Δt and on where in a step a contact begins.

#include "sim/contact_law.hpp"
#include "sim/pair_forces.hpp"
#include "sim/peculiar_sums.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

/// How a step ends. `velocities`: with the second half kick, so vx, vy are the step's end
/// velocities. `kick_pending`: the second half kick is left to the next step's first pass
/// (one pass over memory and one barrier fewer), done there as two separate adds
/// v += h f, v += h f, so the bits are those of `velocities`; until then vx, vy are the
/// half-step velocities (State::kick_pending), and complete_kick() gives the end ones.
enum class StepEnd { velocities, kick_pending };

/// What a step ending with its velocities (StepEnd::velocities) also takes from the particles
/// right after their second half kick, chunk by chunk on the thread that kicked them (they are
/// in its cache; one thread reading them all afterwards pulls half of them across cores).
struct EndChecks {
  bool kinetics = false;     ///< in: take the peculiar sums
  PeculiarSums peculiar;     ///< out (kinetics): the chunks summed in order, the bits of one loop
  bool non_finite = false;   ///< out: some position or velocity is NaN or ±Inf (first_non_finite finds it)
};

/// One step: half kick, drift (with the non-affine displacement for the list criterion), the
/// Lees–Edwards offset advanced by γ̇ L Δt, re-entry through the sheared boundary, list rebuild
/// if needed, forces at the new positions, second half kick (or left pending, see StepEnd),
/// and the end-of-step checks if `checks` is given (only with StepEnd::velocities).
PairSums velocity_verlet_step(State& s, const SpringDashpot& law, double dt, bool virial, bool track,
                              StepEnd end = StepEnd::velocities, EndChecks* checks = nullptr);

/// Applies a pending second half kick (no-op otherwise): afterwards vx, vy, fx, fy are those
/// of a step taken with StepEnd::velocities, bit for bit.
void complete_kick(State& s);

/// Forces at the current state (start of a run, or after the state was changed by hand).
PairSums initial_forces(State& s, const SpringDashpot& law, bool track);

}  // namespace jamflow::sim
