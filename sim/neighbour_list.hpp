#pragma once
// Cell list + half Verlet list with a skin, valid across the sheared Lees–Edwards boundary at
// any offset. The rebuild criterion knows the shear is affine: a pair's separation changes by
// the two non-affine displacements plus the affine shear of the pair vector, Δγ r_y, so only
// the non-affine motion and Δγ times the list range eat the skin.

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/state.hpp"
#include "sim/step_team.hpp"

namespace jamflow::sim {

/// Rebuilds s.list: re-sorts the particles by cell (memory locality; the arrays are permuted,
/// s.id keeps the original numbers), collects every pair with r < σ_ij + skin, carries the
/// contact flags of pairs that were touching over to the new list, and resets the drift
/// accumulators. Deterministic: a function of the state only. Reuses kept_build_scratch().
void build_neighbour_list(State& s);

/// What the phases of a build share (cell grid, sorted old contacts, per-chunk pair lists).
struct BuildScratch {
  struct Part {
    std::vector<std::int32_t> i, j, bi, bj;
    std::vector<std::uint8_t> bcode;
    std::size_t at = 0, bat = 0;  ///< where its interior and image pairs go in the list
    /// The old list's touching pairs whose i is one of the chunk's particles (old numbers,
    /// then renumbered in place by index_old_contacts).
    std::vector<std::int32_t> touching_i, touching_j;
  };
  double range = 0, w = 0;
  int nx = 0;
  bool use_cells = false;
  std::vector<int> cell, cell_start, sorted_cell;
  std::vector<std::int32_t> order, sorted_id;  ///< the cell sort: new position k holds old order[k]
  /// vx, vy, fx, fy, diameter in the new order (swapped with the state's: the same colours).
  ParticleArray sorted[5] = {particle_array(ArrayColour::vx), particle_array(ArrayColour::vy),
                             particle_array(ArrayColour::fx), particle_array(ArrayColour::fy),
                             particle_array(ArrayColour::diameter)};
  ParticleArray sorted_xy = particle_array(ArrayColour::xy);  ///< the positions (State::xy) in the new order
  /// The pairs touching before the build (Part::touching_i, _j) in the new order as rows: the
  /// partners q > p of new particle p are contact_partner[contact_start[p] …
  /// contact_start[p + 1]) (a lookup per new pair, not a search).
  std::vector<std::int32_t> contact_start, contact_partner;
  std::vector<Part> parts;

  /// Heap bytes its vectors hold (capacity).
  std::size_t heap_bytes() const;
};

/// The calling thread's scratch, kept from build to build: a build then allocates nothing
/// (its ~100 bytes per particle of vectors keep their capacity, and swap_sorted trades the
/// state's arrays for the scratch's), where a fresh scratch took new pages each time — page
/// faults, which take the memory-map lock a team's threads share. build_neighbour_list uses
/// it; a threaded step takes it before its parallel region and hands it to the team (a
/// thread_local named inside would be each thread's own).
BuildScratch& kept_build_scratch();
/// Heap bytes of that scratch (part of a run's memory; bench_engine counts it).
std::size_t kept_build_scratch_bytes();

/// The same build by the members of a team (every member calls it, with one shared
/// scratch): the sort runs on one thread, the old contacts' collection and the pair scan are
/// cut into `chunks` pieces (one per member of a full team), joined in chunk order, so the list
/// is the same for any count.
/// With a solo member it is the serial build.
void build_neighbour_list_in_team(State& s, BuildScratch& scratch, const TeamMember& team, int chunks);

/// Fills list.range2 (σ_ij²) from the diameters (after a build or a checkpoint restore).
void set_pair_ranges(State& s);

/// True when some pair outside the list could have come within contact range: with d the
/// largest non-affine displacement since the build and Δγ the strain since the build,
/// 2d + Δγ (σ_max + skin + 4d) >= skin (the affine term bounds Δγ |r_y| along the way).
inline bool needs_rebuild(double max_drift2, double strain_since_build, double sigma_max, double skin) {
  const double d = std::sqrt(max_drift2);
  return 2 * d + strain_since_build * (sigma_max + skin + 4 * d) >= skin;
}
inline bool needs_rebuild(const NeighbourList& list) {
  return needs_rebuild(list.max_drift2, list.strain_since_build, list.sigma_max, list.skin);
}

/// Every pair (i < j) with r_ij < σ_ij + extra by brute force over all images (tests).
std::vector<std::pair<int, int>> brute_force_pairs(const State& s, double extra);

}  // namespace jamflow::sim
