#pragma once
// Contact forces over the Verlet list (one flat loop over list pairs, branch on contact), with
// the contact virial of eqs. P:ex and S:calc only on sampling steps and the new-contact count
// only when collisions are measured.

#include <cstdint>

#include "sim/contact_law.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

struct PairSums {
  double virial_trace = 0;  ///< Σ_{i<j} r_ij f_ij                 (eq. P:ex)
  double virial_xy = 0;     ///< Σ_{i<j} x_ij y_ij / r_ij f_ij     (eq. S:calc)
  long long contacts = 0;   ///< pairs with r_ij < σ_ij
  long long new_contacts = 0;
  double worst_overlap = 0;  ///< largest δ/σ_ij seen (failure detection)
  int worst_particle = -1;   ///< index (current order) of a particle of that pair
};

/// Sets s.fx, s.fy to the contact forces at the current positions and velocities.
/// Virial: accumulate the virial and count contacts. Track: maintain list.in_contact and count
/// contacts that began since the last call.
PairSums compute_pair_forces(State& s, const SpringDashpot& law, bool virial, bool track);

}  // namespace jamflow::sim
