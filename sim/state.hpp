#pragma once
// The dynamical state of one run: N disks as structure of arrays (double precision), the
// Lees–Edwards box and the neighbour list. Everything that determines future bits lives here
// or in the Sampler, so a checkpoint of both continues a run bit-exactly.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "sim/particle_array.hpp"

namespace jamflow::sim {

/// Half Verlet list (i < j in the current particle order) with per-pair contact flags.
struct NeighbourList {
  /// Pair k joins particles i(k) and j(k), kept as the byte offsets of their (x, y) in
  /// State::xy, 16 i and 16 j (N ≤ 1e8 fits in 32 bits): the pair loop addresses the positions
  /// without shifting an index (two instructions of ~12 per pair, +3–4 % at N = 2401), and
  /// the list holds no second copy of the pairs.
  std::vector<std::uint32_t> xy_byte_i, xy_byte_j;
  std::size_t size() const { return xy_byte_i.size(); }
  std::int32_t i(std::size_t k) const { return static_cast<std::int32_t>(xy_byte_i[k] >> 4); }
  std::int32_t j(std::size_t k) const { return static_cast<std::int32_t>(xy_byte_j[k] >> 4); }
  static std::uint32_t xy_byte(std::int32_t p) { return static_cast<std::uint32_t>(p) << 4; }
  /// The first pair of [begin, end) whose i is p or later (each segment, interior and image, is
  /// sorted by i, as builds leave it).
  std::size_t first_pair_from(std::size_t begin, std::size_t end, std::int32_t p) const {
    return static_cast<std::size_t>(
        std::lower_bound(xy_byte_i.begin() + begin, xy_byte_i.begin() + end, xy_byte(p)) - xy_byte_i.begin());
  }
  /// Pair k overlapped at the last tracked force evaluation exactly when in_contact[k] ==
  /// contact_stamp: each tracked evaluation takes the next stamp and writes it only for the
  /// pairs in contact, so the ~93 % of pairs not touching cost no store (touching()).
  std::vector<std::uint8_t> in_contact;
  std::uint8_t contact_stamp = 1;
  /// Which image of j pair k sees, fixed at the build: code = 5 (s_y + 1) + (s_x + 2), the
  /// image sitting s_y boxes up (x shifted by s_y δ, v_x by s_y γ̇L) and s_x ∈ [−2, 2] boxes
  /// right (lees_edwards_box.hpp).
  /// Valid because particles are wrapped back into the box only at builds.
  std::vector<std::uint8_t> image;
  /// σ_ij² of each pair (the contact test r² < σ_ij² without a multiply), from the diameters.
  std::vector<double> range2;
  /// Pairs [0, interior) see j itself (image code own_image): the pair loop skips the image shift there.
  std::size_t interior = 0;
  double skin = 0.2;
  double sigma_max = 1.0;                ///< largest σ_ij, the contact range
  double strain_since_build = 0;         ///< Δγ since the last build (affine part of the criterion)
  double max_drift2 = 0;                 ///< running max of |non-affine displacement|² since build
  /// Times the offset wrapped from L back to 0 since the build: the x shift of an image above
  /// is s_y (δ + wraps L) for the image codes fixed at the build.
  long long offset_wraps = 0;
  long long builds = 0;
  /// For threaded evaluations (pair_forces.hpp, owner computes): thread t of `threads`
  /// adds forces only into its own particles [split[t], split[t+1]) (thread_split.hpp: about
  /// N/T each at first, then following the threads' measured speed; no bit depends on it); its
  /// interior pairs are those from incoming[t] (the first whose j is one of its particles while
  /// i is not) to the end of the pairs whose i is its own, own[t] … own[t+1]. Found for build
  /// `ranges_build`.
  std::vector<std::int32_t> split;
  std::vector<std::size_t> incoming, own;
  int ranges_threads = 0;
  long long ranges_build = -1;

  bool touching(std::size_t k) const { return in_contact[k] == contact_stamp; }
  /// Before a tracked evaluation: the next stamp. Stale stamps only ever lie below the
  /// previous one, and before the byte wraps the flags are reset to 0/1 with stamp 1.
  void begin_tracked_evaluation() {
    if (contact_stamp == 255) {
      for (auto& f : in_contact) f = f == contact_stamp;
      contact_stamp = 1;
    }
    ++contact_stamp;
  }
  /// The contact flags as 0/1 (what a checkpoint stores; restored with contact_stamp = 1).
  std::vector<std::uint8_t> contact_flags() const {
    std::vector<std::uint8_t> f(in_contact.size());
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = touching(k);
    return f;
  }
};

struct State {
  int N = 0;
  /// Box side. y is measured from the centre: at each list build every particle is brought
  /// into x ∈ [0, L), y ∈ [−L/2, L/2); between builds coordinates are left unwrapped (the
  /// pairs' images are fixed in the list), so they may stray slightly outside.
  double L = 0;
  double offset = 0;     ///< Lees–Edwards offset δ ∈ [0, L) of the image above (DESIGN.md §1)
  double gamma_dot = 0;  ///< shear rate now applied (0 while preparing)
  /// The positions, x and y interleaved (xy[2k], xy[2k + 1]): the pair loop loads a particle's
  /// in one 16-byte load from one cache line, and the drift streams one array, not two plus a
  /// packed copy (at N = 200 000, where every step streams from memory, that is what costs).
  /// Each array starts at its own offset within a page (particle_array.hpp: the loops that
  /// stream them together would otherwise meet in the same cache sets).
  ParticleArray xy = particle_array(ArrayColour::xy);
  ParticleArray vx = particle_array(ArrayColour::vx), vy = particle_array(ArrayColour::vy);
  ParticleArray fx = particle_array(ArrayColour::fx), fy = particle_array(ArrayColour::fy);
  ParticleArray diameter = particle_array(ArrayColour::diameter);
  /// Non-affine displacement since the last list build.
  ParticleArray ux = particle_array(ArrayColour::ux), uy = particle_array(ArrayColour::uy);
  std::vector<std::int32_t> id;  ///< original particle number (arrays are re-sorted by cell)
  NeighbourList list;
  int threads = 1;  ///< OpenMP threads for the pair and integration loops (a parameter, not state)
  /// Threaded steps move list.split towards equal time per thread at list builds (speed only:
  /// off for measurements of equal stripes, bench_engine --equal-split).
  bool balance_threads = true;
  /// The last step left its second half kick to the next one (StepEnd::kick_pending, which
  /// saves a pass over memory and a barrier): vx, vy are the half-step velocities, and fx, fy
  /// the forces their second half kick still has to add.
  /// complete_kick() (integrator.hpp) applies it; never pending when anything else reads the
  /// velocities or forces (checkpoints, sampling, the final state).
  bool kick_pending = false;
  double pending_half_dt = 0;

  double& x(std::size_t k) { return xy[2 * k]; }
  double& y(std::size_t k) { return xy[2 * k + 1]; }
  double x(std::size_t k) const { return xy[2 * k]; }
  double y(std::size_t k) const { return xy[2 * k + 1]; }
  /// One coordinate of every particle as its own array (files, tests): 0 for x, 1 for y.
  std::vector<double> coordinate(int axis) const {
    std::vector<double> c(static_cast<std::size_t>(N));
    for (std::size_t k = 0; k < c.size(); ++k) c[k] = xy[2 * k + static_cast<std::size_t>(axis)];
    return c;
  }
  /// Sets the positions from two arrays of length N (N must already be set).
  void set_positions(const std::vector<double>& xs, const std::vector<double>& ys) {
    xy.resize(2 * xs.size());
    for (std::size_t k = 0; k < xs.size(); ++k) xy[2 * k] = xs[k], xy[2 * k + 1] = ys[k];
  }

  void resize(int n) {
    N = n;
    for (auto* v : {&vx, &vy, &fx, &fy, &diameter, &ux, &uy}) v->assign(n, 0.0);
    xy.assign(2 * static_cast<std::size_t>(n), 0.0);
    id.resize(n);
    for (int k = 0; k < n; ++k) id[k] = k;
  }
};

}  // namespace jamflow::sim
