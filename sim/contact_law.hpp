#pragma once
// The linear spring-dashpot contact of paper section 3.1 (eqs. elastic:force and dis:lin),
// in units m = σ0 = k = 1 with all masses equal (DESIGN.md §1).

#include <cmath>
#include <numbers>

namespace jamflow::sim {

/// Dashpot ζ that gives restitution e for the exact (continuous-time) two-body collision:
/// e = exp(−π ζ / sqrt(2k/m − ζ²)), inverted with ℓ = −ln e: ζ = sqrt(2k/m) ℓ / sqrt(π² + ℓ²).
inline double damping_from_restitution(double e) {
  const double ell = -std::log(e);
  return std::sqrt(2.0) * ell / std::sqrt(std::numbers::pi * std::numbers::pi + ell * ell);
}

/// Contact duration t_c = π / sqrt(2k/m − ζ²): half the period of the damped relative
/// oscillation of two unit masses (reduced mass 1/2).
inline double contact_time(double zeta) { return std::numbers::pi / std::sqrt(2.0 - zeta * zeta); }

/// Restitution of the continuous two-body collision for dashpot ζ: e = exp(−ζ t_c).
inline double restitution_from_damping(double zeta) { return std::exp(-zeta * contact_time(zeta)); }

/// The normal contact force, repulsive positive: f = k δ − ζ v_n with overlap δ = σ_ij − r_ij
/// and v_n = (v_i − v_j)·r̂_ij. Not clipped at zero: the dashpot may pull at the end of a
/// contact, as the restitution formula assumes.
struct SpringDashpot {
  double zeta = 0;
  double force(double overlap, double v_n) const { return overlap - zeta * v_n; }
};

}  // namespace jamflow::sim
