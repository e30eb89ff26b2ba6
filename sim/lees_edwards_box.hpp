#pragma once
// Lees–Edwards images (DESIGN.md §1): the image of the box above (y + L) is displaced in x by
// +δ and moves with +γ̇L; a particle leaving through the top re-enters at the bottom with
// x − δ and v_x − γ̇L, and the reverse at the bottom.

#include <cmath>
#include <cstdint>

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
  double shift;    ///< s_y
  double shift_x;  ///< s_x: boxes to the right, after the s_y δ shift
};

inline PairVector nearest_image(double xi, double yi, double xj, double yj, double L, double inv_L,
                                double offset) {
  double dy = yi - yj;
  const double s = nearest_integer(dy * inv_L);
  dy -= s * L;
  double dx = xi - xj - s * offset;
  const double sx = nearest_integer(dx * inv_L);
  dx -= L * sx;
  return {dx, dy, s, sx};
}

/// Advances the offset by γ̇ L dt, kept in [0, L) so long runs lose no precision; counts
/// the wraps (γ̇ ≥ 0, at most one per step).
inline double advance_offset(double offset, double gamma_dot, double L, double dt, long long* wraps = nullptr) {
  offset += gamma_dot * L * dt;
  if (offset >= L) {
    offset -= L;
    if (wraps) ++*wraps;
  }
  return offset;
}

/// Image codes: code = 5 (s_y + 1) + (s_x + 2). s_x spans −2 … 2 because the x distance of
/// an image above or below is taken after its ±δ shift, with δ ∈ [0, L): x_i − x_j − s_y δ
/// lies in (−2L, 2L), so its nearest periodic copy can be two boxes away.
inline constexpr int image_count = 15;
inline constexpr std::uint8_t own_image = 7;  ///< s_y = s_x = 0: j itself

/// The displacement of each image (codes of NeighbourList::image) at the current
/// offset: r_ij = r_i − r_j − (x[c], y[c]), v_ij = v_i − v_j − (vx[c], 0).
struct ImageTable {
  double x[image_count], y[image_count], vx[image_count];
  /// `offset` as seen by the list: δ + (wraps since the build) L.
  ImageTable(double L, double offset, double gamma_dot) {
    for (int sy = -1; sy <= 1; ++sy)
      for (int sx = -2; sx <= 2; ++sx) {
        const int c = 5 * (sy + 1) + (sx + 2);
        x[c] = sy * offset + sx * L;
        y[c] = sy * L;
        vx[c] = sy * gamma_dot * L;
      }
  }
};

inline std::uint8_t image_code(const PairVector& r) {
  return static_cast<std::uint8_t>(5 * (static_cast<int>(r.shift) + 1) + (static_cast<int>(r.shift_x) + 2));
}

/// Position and velocity of particle k brought into the box (for profiles, snapshots and the
/// final state; the dynamics keeps unwrapped coordinates between list builds).
struct BoxedParticle {
  double x, y, vx;
};
inline BoxedParticle boxed(const State& s, int k) {
  BoxedParticle b{s.x(k), s.y(k), s.vx[k]};
  const double sy = std::floor((b.y + 0.5 * s.L) / s.L);
  b.y -= sy * s.L;
  b.x -= sy * s.offset;
  b.vx -= sy * s.gamma_dot * s.L;
  b.x -= s.L * std::floor(b.x / s.L);
  return b;
}

/// Brings particle k back into the box (its excursion is less than one box).
inline void wrap_into_box(State& s, int k) {
  const double hL = 0.5 * s.L;
  if (s.y(k) >= hL) {
    s.y(k) -= s.L;
    s.x(k) -= s.offset;
    s.vx[k] -= s.gamma_dot * s.L;
  } else if (s.y(k) < -hL) {
    s.y(k) += s.L;
    s.x(k) += s.offset;
    s.vx[k] += s.gamma_dot * s.L;
  }
  s.x(k) -= s.L * std::floor(s.x(k) / s.L);
  if (s.x(k) >= s.L) s.x(k) -= s.L;
}

}  // namespace jamflow::sim
