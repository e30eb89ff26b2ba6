#pragma once
// Small random disk configurations for the engine's unit tests (overlaps allowed).

#include <gsl/gsl_rng.h>

#include <cmath>
#include <numbers>

#include "sim/state.hpp"

namespace jamflow::sim::testing {

/// N bidisperse disks (80% of diameter 0.5) at area fraction phi, uniformly random.
inline State random_state(int N, double phi, unsigned long seed, double skin = 0.2) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  State s;
  s.resize(N);
  const int small = static_cast<int>(0.8 * N);
  s.L = std::sqrt(std::numbers::pi / 4 * (small * 0.25 + (N - small)) / phi);
  s.list.skin = skin;
  for (int k = 0; k < N; ++k) {
    s.diameter[k] = k < small ? 0.5 : 1.0;
    s.x(k) = gsl_rng_uniform(rng) * s.L;
    s.y(k) = (gsl_rng_uniform(rng) - 0.5) * s.L;
    s.vx[k] = 1e-2 * (gsl_rng_uniform(rng) - 0.5);
    s.vy[k] = 1e-2 * (gsl_rng_uniform(rng) - 0.5);
  }
  gsl_rng_free(rng);
  return s;
}

}  // namespace jamflow::sim::testing
