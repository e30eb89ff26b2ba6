// The pair loop. Contacts are rare (~0.2 per particle at φ = 0.80 against ~3 list pairs per
// particle), so the loop is mostly a distance test and a well-predicted branch.

#include "sim/pair_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sim/lees_edwards_box.hpp"

namespace jamflow::sim {
namespace {

template <bool Virial, bool Track>
PairSums pair_loop(State& s, const SpringDashpot& law) {
  PairSums sums;
  const double L = s.L, inv_L = 1.0 / L, offset = s.offset, shear_velocity = s.gamma_dot * s.L;
  const double zeta = law.zeta;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const double* __restrict diam = s.diameter.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  const std::int32_t* __restrict li = s.list.i.data();
  const std::int32_t* __restrict lj = s.list.j.data();
  std::uint8_t* __restrict touching = s.list.in_contact.data();
  std::fill(fx, fx + s.N, 0.0);
  std::fill(fy, fy + s.N, 0.0);
  const std::size_t npairs = s.list.i.size();
  for (std::size_t k = 0; k < npairs; ++k) {
    const int i = li[k], j = lj[k];
    const PairVector r = nearest_image(x[i], y[i], x[j], y[j], L, inv_L, offset);
    const double r2 = r.dx * r.dx + r.dy * r.dy;
    const double sigma = 0.5 * (diam[i] + diam[j]);
    if (r2 < sigma * sigma) {
      const double dist = std::sqrt(r2);
      const double nx = r.dx / dist, ny = r.dy / dist;
      // The image of j moves with +shift γ̇L in x (DESIGN.md §1).
      const double vn = (vx[i] - vx[j] - r.shift * shear_velocity) * nx + (vy[i] - vy[j]) * ny;
      const double overlap = sigma - dist;
      const double f = overlap - zeta * vn;  // eqs. elastic:force + dis:lin, k = 1
      fx[i] += f * nx;
      fy[i] += f * ny;
      fx[j] -= f * nx;
      fy[j] -= f * ny;
      if (overlap > sums.worst_overlap * sigma) {
        sums.worst_overlap = overlap / sigma;
        sums.worst_particle = i;
      }
      if constexpr (Virial) {
        sums.virial_trace += dist * f;
        sums.virial_xy += r.dx * r.dy / dist * f;
        ++sums.contacts;
      }
      if constexpr (Track) {
        if (!touching[k]) {
          touching[k] = 1;
          ++sums.new_contacts;
        }
      }
    } else if constexpr (Track) {
      touching[k] = 0;
    }
  }
  return sums;
}

}  // namespace

PairSums compute_pair_forces(State& s, const SpringDashpot& law, bool virial, bool track) {
  if (virial) return track ? pair_loop<true, true>(s, law) : pair_loop<true, false>(s, law);
  return track ? pair_loop<false, true>(s, law) : pair_loop<false, false>(s, law);
}

}  // namespace jamflow::sim
