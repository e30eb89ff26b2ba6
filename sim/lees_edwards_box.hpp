#pragma once
// Lees–Edwards images (DESIGN.md §1): the image of the box above (y + L) is displaced in x by
// +δ and moves with +γ̇L; a particle leaving through the top re-enters at the bottom with
// x − δ and v_x − γ̇L, and the reverse at the bottom.

#include <cmath>

#include "sim/state.hpp"

namespace jamflow::sim {

/// Rounds to the nearest integer without a libm call (|a| < 2^52).
inline double nearest_integer(double a) {
  return static_cast<double>(static_cast<long long>(a + (a >= 0 ? 0.5 : -0.5)));
}

/// Pair vector r_i − r_j to the nearest image of j, with shift = how many boxes up j's image
/// sits (−1, 0, +1): the image's velocity is v_j + shift γ̇L e_x.
struct PairVector {
  double dx, dy;
  double shift;
};

inline PairVector nearest_image(double xi, double yi, double xj, double yj, double L, double inv_L,
                                double offset) {
  double dy = yi - yj;
  const double s = nearest_integer(dy * inv_L);
  dy -= s * L;
  double dx = xi - xj - s * offset;
  dx -= L * nearest_integer(dx * inv_L);
  return {dx, dy, s};
}

/// Advances the offset by γ̇ L dt, kept in [0, L) so long runs lose no precision.
inline double advance_offset(double offset, double gamma_dot, double L, double dt) {
  offset += gamma_dot * L * dt;
  offset -= L * std::floor(offset / L);
  if (offset >= L) offset -= L;  // floor round-off at the upper edge
  return offset;
}

/// Brings particle k back into the box after a drift (crossings at most one box per step).
inline void wrap_into_box(State& s, int k) {
  const double hL = 0.5 * s.L;
  if (s.y[k] >= hL) {
    s.y[k] -= s.L;
    s.x[k] -= s.offset;
    s.vx[k] -= s.gamma_dot * s.L;
  } else if (s.y[k] < -hL) {
    s.y[k] += s.L;
    s.x[k] += s.offset;
    s.vx[k] += s.gamma_dot * s.L;
  }
  s.x[k] -= s.L * std::floor(s.x[k] / s.L);
  if (s.x[k] >= s.L) s.x[k] -= s.L;
}

}  // namespace jamflow::sim
