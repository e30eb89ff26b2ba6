#pragma once
// Preparation protocol (paper section 3.3, DESIGN.md §1): random positions at the target φ,
// overlap removal (FIRE, overlap_removal.hpp) until the elastic energy vanishes or stops falling, a short
// unsheared elastic MD at the initial temperature, then the γ̇ y profile imposed.

#include <cstdint>

#include "sim/engine.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

struct OverlapRemoval;

/// The initial temperature "auto": the kinetic-theory estimate of the sheared steady state,
/// T = T_K*(φ') m γ̇² s0² / (1 − e²) (eq. TK) with φ' = min(φ, 0.65) (T_K* diverges at
/// φ_η = 0.71), capped at 1e-3 k σ0² (and used as is when e = 1, where no steady state exists).
double auto_initial_temperature(const Parameters& p, const Derived& d);

/// s0 = sqrt(2π) σ̄ / 8 with σ̄ the number-mean diameter (DESIGN.md §2).
double mean_free_path_scale(const Parameters& p, const Derived& d);

/// Random, overlap-relaxed, elastically equilibrated state at temperature T0 with the shear
/// profile imposed and γ̇ set; forces not yet computed. `steps` counts the integration steps
/// spent (for the throughput figure); `removal`, when given, receives what the overlap removal
/// reached.
State prepare_state(const Parameters& p, const Derived& d, double T0, long long& steps,
                    OverlapRemoval* removal = nullptr);

/// Continuation protocol: the final state of a predecessor's result.h5, rescaled affinely to
/// this run's box and shear rate (peculiar velocities kept).
State continue_from(const Parameters& p, const Derived& d, const std::string& result_h5);

/// Adds γ̇ y to every v_x (the mean flow c(r) = γ̇ y e_x).
void impose_shear_profile(State& s, double gamma_dot);

}  // namespace jamflow::sim
