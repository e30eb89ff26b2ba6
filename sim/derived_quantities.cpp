// ζ, t_c, γ̇ and the box side from the control parameters (DESIGN.md §1), and the engine version.

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "jamflow/version.hpp"
#include "sim/contact_law.hpp"
#include "sim/engine.hpp"
#include "sim/restitution_calibration.hpp"

namespace jamflow::sim {

Derived derive(const Parameters& p) {
  Derived d{};
  // t_c and γ̇ always follow the nominal e (γ̇ = τ_c*/t_c(e) exactly, eq. tau:def); a
  // calibration changes only ζ, so that the integrator's discrete restitution equals e.
  const double zeta_nominal = damping_from_restitution(p.e);
  d.t_c = contact_time(zeta_nominal);
  d.gamma_dot = p.tau_c / d.t_c;
  d.zeta = p.restitution_calibration == "discrete" ? calibrated_damping(p.e, p.dt) : zeta_nominal;
  d.N_small = p.dispersity == "bi" ? static_cast<int>(std::lround(p.small_fraction * p.N)) : 0;
  const double small = p.dispersity == "bi" ? p.size_ratio : 1.0;
  // φ = Σ π σ_i²/4 / L² (DESIGN.md §1).
  const double disk_area =
      std::numbers::pi / 4 * (d.N_small * small * small + static_cast<double>(p.N - d.N_small));
  d.L = std::sqrt(disk_area / p.phi);
  return d;
}

std::string engine_version() {
  // What marks earlier runs stale: the engine's numerical revision, bumped by hand with any
  // change that alters result bits (physics, integrator, summation order). Not the git
  // commit: a commit elsewhere (a report, a test) must not orphan finished runs. The commit
  // and build are recorded beside each run for provenance (campaign's engine.json).
  return fmt::format("jamflow-sim {} (revision {})", jamflow::version, engine_revision);
}

}  // namespace jamflow::sim
