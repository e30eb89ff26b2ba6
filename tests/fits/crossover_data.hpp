#pragma once
// Synthetic P* that follows the "−1" law 2φ_max/(φ_max − φ) (φ_max = 0.841) up to a known
// crossover φ_× and the OH law a (φ_J − φ)^−2 (φ_J = 0.8525) above it, continuous at φ_×
// (a = 2φ_max (φ_J − φ_×)²/(φ_max − φ_×)). τ_ω* = 0.01 exp(−(φ − φ_×)/0.02), so the paper's
// criterion τ_ω* = 0.01 holds exactly at φ_×.

#include <cmath>

#include "fits/theory.hpp"
#include "synthetic.hpp"

namespace jamflow::fits::testing {

inline double switching_P(double phi, double phi_x) {
  namespace th = jamflow::fits::theory;
  const double A = 2 * 0.841;
  const double a = A * (0.8525 - phi_x) * (0.8525 - phi_x) / (0.841 - phi_x);
  return phi <= phi_x ? th::P_d_star(phi, 0.841, A) : th::P_J_star(phi, 0.8525, a);
}

inline double tau_omega(double phi, double phi_x) { return 0.01 * std::exp(-(phi - phi_x) / 0.02); }

/// φ = 0.70 … 0.85 step 0.005 (31 points), 2% noise on P*, 3% on τ_ω*.
inline void add_switching(TableBuilder& b, double phi_x, Rng& rng) {
  const auto phi = grid(0.70, 0.85, 0.005);
  b.column("phi", phi);
  b.noisy("P_star", phi, [&](std::size_t, double x) { return switching_P(x, phi_x); }, 0.02, rng);
  b.noisy("tau_omega_star", phi, [&](std::size_t, double x) { return tau_omega(x, phi_x); }, 0.03, rng);
}

}  // namespace jamflow::fits::testing
