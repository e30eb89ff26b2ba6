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

namespace jamflow::sim {

/// Rebuilds s.list: re-sorts the particles by cell (memory locality; the arrays are permuted,
/// s.id keeps the original numbers), collects every pair with r < σ_ij + skin, carries the
/// contact flags of pairs that were touching over to the new list, and resets the drift
/// accumulators. Deterministic: a function of the state only.
void build_neighbour_list(State& s);

/// Fills list.range2 (σ_ij²) from the diameters (after a build or a checkpoint restore).
void set_pair_ranges(State& s);

/// True when some pair outside the list could have come within contact range: with d the
/// largest non-affine displacement since the build and Δγ the strain since the build,
/// 2d + Δγ (σ_max + skin + 4d) >= skin (the affine term bounds Δγ |r_y| along the way).
inline bool needs_rebuild(const NeighbourList& list) {
  const double d = std::sqrt(list.max_drift2);
  return 2 * d + list.strain_since_build * (list.sigma_max + list.skin + 4 * d) >= list.skin;
}

/// Every pair (i < j) with r_ij < σ_ij + extra by brute force over all images (tests).
std::vector<std::pair<int, int>> brute_force_pairs(const State& s, double extra);

}  // namespace jamflow::sim
