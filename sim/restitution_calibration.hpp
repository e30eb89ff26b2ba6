#pragma once
// The discrete integrator's restitution: a head-on two-body collision run through the
// engine's own step, averaged over the phase at which the contact begins within a step, and
// the dashpot ζ that makes that average equal a target e (restitution_calibration "discrete").

namespace jamflow::sim {

struct BinaryCollision {
  double restitution;   ///< −(relative normal velocity after)/(before)
  double contact_time;  ///< start and end of the overlap interpolated inside their steps
};

/// One head-on collision of two unit-mass disks (σ = 1) whose contact begins a fraction
/// `phase` ∈ [0, 1) of a step after a step boundary.
BinaryCollision head_on_collision(double zeta, double dt, double phase);

/// Averages over `phases` evenly spaced start phases.
BinaryCollision phase_averaged_collision(double zeta, double dt, int phases = 32);

/// ζ whose phase-averaged discrete restitution equals e (bisection; cached per (e, dt)).
double calibrated_damping(double e, double dt);

}  // namespace jamflow::sim
