#pragma once
// The discrete integrator's restitution: a head-on two-body collision run through the
// engine's own step, averaged over the phase at which the contact begins within a step, and
// the dashpot ζ that makes that average equal a target e (restitution_calibration "discrete").

namespace jamflow::sim {

struct BinaryCollision {
  double restitution;   ///< −(relative normal velocity after)/(before)
  double contact_time;  ///< start and end of the overlap interpolated inside their steps
};

/// Start phases of the calibration's midpoint quadrature. The restitution jumps where the
/// number of steps in contact changes, so the rule converges only like 1/phases; for e → 1 the
/// phase spread (0.005 at Δt = 0.2, 0.04–0.08 at Δt ≥ 0.3) dwarfs 1 − e = 1e-4. 2048 phases
/// keep the quadrature error below 1e-4 of 1 − e at e = 0.9999 up to Δt = 0.4 (32 phases gave
/// −2.5 % at Δt = 0.2 and −11 % at Δt = 0.4), for ~2–16 ms per evaluation.
inline constexpr int calibration_phases = 2048;

/// One head-on collision of two unit-mass disks (σ = 1) whose contact begins a fraction
/// `phase` ∈ [0, 1) of a step after a step boundary.
BinaryCollision head_on_collision(double zeta, double dt, double phase);

/// Averages over `phases` evenly spaced start phases (midpoint rule).
BinaryCollision phase_averaged_collision(double zeta, double dt, int phases = calibration_phases);

/// ζ whose phase-averaged discrete restitution equals e to 1e-12 over calibration_phases (fewer,
/// in proportion, below Δt = t_c/20); Illinois regula falsi on a bracket; cached per (e, dt).
double calibrated_damping(double e, double dt);

/// Phase-averaged discrete restitution with the continuous-formula ζ (calibration "none"),
/// cached per (e, dt). Above 1 the run's collisions gain energy on average.
double uncalibrated_mean_restitution(double e, double dt);

}  // namespace jamflow::sim
