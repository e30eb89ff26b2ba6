// Finite-Δt restitution (issue 7): the discrete restitution and contact time of a head-on
// binary collision run through the engine's own velocity-Verlet step, for each requested e
// and Δt, with restitution_calibration "none" (ζ from the continuous formula) and "discrete"
// (ζ re-tuned so that the calibration's 2048-phase mean equals e; 32 phases before the fix of
// engine finding 2). The mean is over many contact start phases
// within a step; min/max/std show how much one collision depends on where it starts.
//
//   restitution_vs_dt [--phases 1024] > restitution_vs_dt.csv
//
// Cheap (a few CPU seconds): the linear law makes e and t_c independent of the impact speed,
// so one two-body collision per phase is the whole experiment.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "sim/contact_law.hpp"
#include "sim/engine.hpp"
#include "sim/restitution_calibration.hpp"

using namespace jamflow::sim;

namespace {

struct PhaseStatistics {
  double e_mean = 0, e_min = 1e300, e_max = -1e300, e_std = 0;
  double tc_mean = 0, tc_min = 1e300, tc_max = -1e300;
};

PhaseStatistics over_phases(double zeta, double dt, int phases) {
  PhaseStatistics s;
  double e2 = 0;
  for (int k = 0; k < phases; ++k) {
    const BinaryCollision c = head_on_collision(zeta, dt, (k + 0.5) / phases);
    s.e_mean += c.restitution / phases;
    e2 += c.restitution * c.restitution / phases;
    s.e_min = std::min(s.e_min, c.restitution);
    s.e_max = std::max(s.e_max, c.restitution);
    s.tc_mean += c.contact_time / phases;
    s.tc_min = std::min(s.tc_min, c.contact_time);
    s.tc_max = std::max(s.tc_max, c.contact_time);
  }
  s.e_std = std::sqrt(std::max(0.0, e2 - s.e_mean * s.e_mean));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int phases = 1024;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--phases") && a + 1 < argc) {
      phases = std::atoi(argv[++a]);
    } else {
      std::fprintf(stderr, "usage: restitution_vs_dt [--phases N]\n");
      return 2;
    }
  }
  if (phases < 1) return 2;
  const double es[] = {0.1, 0.5, 0.9, 0.99, 0.999, 0.9999};
  const double dts[] = {0.02, 0.05, 0.1, 0.2, 0.3, 0.4};
  std::printf("# %s, %d start phases per collision\n", engine_version().c_str(), phases);
  std::printf("e,dt,calibration,zeta,t_c,dt_over_t_c,e_mean,e_min,e_max,e_std,rel_err_1me,"
              "rel_err_1me2,e_mean_32,tc_mean,tc_min,tc_max,rel_err_tc\n");
  for (const double e : es) {
    for (const double dt : dts) {
      for (const char* calibration : {"none", "discrete"}) {
        const bool discrete = !std::strcmp(calibration, "discrete");
        const double zeta = discrete ? calibrated_damping(e, dt) : damping_from_restitution(e);
        // t_c is the nominal contact time the engine uses for γ̇ in both cases.
        const double t_c = contact_time(damping_from_restitution(e));
        const PhaseStatistics s = over_phases(zeta, dt, phases);
        // The 32-phase mean is the quadrature the calibration used to bisect on (before the fix
        // of engine finding 2): kept to show how far 32 phases are from the many-phase mean.
        const double e_mean_32 = phase_averaged_collision(zeta, dt, 32).restitution;
        // 1 − e and 1 − e² are what set the dissipation (T* ∝ 1/(1 − e²)): their relative
        // errors are the meaningful measure for e → 1, where e itself barely moves.
        const double err_1me = ((1 - s.e_mean) - (1 - e)) / (1 - e);
        const double err_1me2 = ((1 - s.e_mean * s.e_mean) - (1 - e * e)) / (1 - e * e);
        std::printf("%g,%g,%s,%.10g,%.10g,%.6g,%.10g,%.10g,%.10g,%.4g,%.6g,%.6g,%.10g,%.10g,%.10g,%.10g,%.6g\n", e, dt,
                    calibration, zeta, t_c, dt / t_c, s.e_mean, s.e_min, s.e_max, s.e_std, err_1me, err_1me2,
                    e_mean_32, s.tc_mean, s.tc_min, s.tc_max, s.tc_mean / t_c - 1);
      }
    }
  }
  return 0;
}
