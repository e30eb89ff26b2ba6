#pragma once
// The kinetic part of the stress and the temperature (eq. P:ex): sums over the peculiar momenta
// p_i = m (v_i − γ̇ y_i e_x), m = 1. One loop for the sampler and for a step that takes them
// while its team still holds the particles in cache (EndChecks in integrator.hpp).

#include "sim/state.hpp"

namespace jamflow::sim {

struct PeculiarSums {
  double p2 = 0;   ///< Σ |p_i|²
  double pxy = 0;  ///< Σ p_x p_y
};

/// Adds particles [begin, end) to `acc`, in particle order: chunks taken in order onto one
/// accumulator give the bits of a single loop over all particles (no reassociation).
inline void add_peculiar_sums(const State& s, int begin, int end, PeculiarSums& acc) {
  double p2 = acc.p2, pxy = acc.pxy;
  for (int k = begin; k < end; ++k) {
    const double px = s.vx[k] - s.gamma_dot * s.y(k);
    p2 += px * px + s.vy[k] * s.vy[k];
    pxy += px * s.vy[k];
  }
  acc = {p2, pxy};
}

}  // namespace jamflow::sim
