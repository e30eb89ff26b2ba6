#pragma once
// The pair loop itself, compiled twice: for baseline x86-64 (pair_forces.cpp) and with AVX's
// three-operand encodings (pair_forces_avx.cpp, -mavx, no FMA: the same IEEE operations in the
// same order, so the same bits; pair_forces.cpp picks one at run time). Included only there.
// Contacts are rare (~0.2 per particle at φ = 0.80 against ~3 list pairs per particle), so
// the loop is mostly a distance test and a well-predicted branch: the hot path is two index
// loads, one 16-byte load and subtraction of interleaved (x, y) per particle, the squared
// distance against the pair's stored σ_ij², and a branch; contact flags are stamped only
// for pairs in contact (NeighbourList::in_contact). Near jamming, where a third of the pairs
// touch and that branch is mispredicted, blocks of pairs take two passes instead (pair_range).
// Pairs inside the box come first and need no image shift; the few across a boundary follow.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/lees_edwards_box.hpp"
#include "sim/pair_forces.hpp"

namespace jamflow::sim::JAMFLOW_PAIR_LOOP_NS {

/// Two doubles in one SSE register: (x, y) of a particle, loaded and subtracted at once.
/// may_alias: the storage is an array of double (State::xy).
typedef double v2d __attribute__((vector_size(16), may_alias));

/// Pairs [begin, end) of the list, forces added into fx, fy (Owned: only those on `owned`
/// particles, and only pairs whose i is owned counted in the sums and stamped).
/// Shifted: the pairs see an image of j (code != own_image), displaced as ImageTable says.
/// The pairs go in blocks, each in one of two ways (PairPass), as the previous block's share of
/// contacts says: one pass with a branch on contact where contacts are rare, or, where they are
/// frequent (~37 % of the pairs at φ = 0.84, against ~4 % at 0.80) and that branch is
/// mispredicted, two — the distance test of every pair writing the block offsets of the pairs
/// in contact without a branch, then the contacts. Both do the same operations on the same
/// pairs in the same order: the same bits.
template <bool Virial, bool Track, bool Shifted, bool Owned>
void pair_range(const State& s, std::uint8_t* __restrict touching, double zeta, std::uint8_t stamp, const ImageTable& images,
                PairPass pass, std::size_t begin, std::size_t end, double* __restrict fx, double* __restrict fy,
                const OwnedRange& owned, PairSums& sums) {
  const char* __restrict xy = reinterpret_cast<const char*>(s.xy.data());
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const double* __restrict diameter = s.diameter.data();
  const std::uint32_t* __restrict li = reinterpret_cast<const std::uint32_t*>(s.list.i.data());
  const std::uint32_t* __restrict lj = reinterpret_cast<const std::uint32_t*>(s.list.j.data());
  const double* __restrict cut2 = s.list.range2.data();
  const std::uint8_t* __restrict code = s.list.image.data();
  double worst = sums.worst_overlap, vir = 0, vir_xy = 0;
  long long contacts = 0, fresh = 0;
  int worst_particle = sums.worst_particle;
  const std::uint8_t previous = static_cast<std::uint8_t>(stamp - 1);
  // Pair k's separation (x_i − x_j, y_i − y_j) and its square, from the byte offsets of the
  // (x, y) pairs.
  auto separation = [&](std::size_t k, std::size_t oi, std::size_t oj, v2d& d) {
    d = *reinterpret_cast<const v2d*>(xy + oi) - *reinterpret_cast<const v2d*>(xy + oj);
    if constexpr (Shifted) d -= v2d{images.x[code[k]], images.y[code[k]]};
    const v2d d2 = d * d;
    return d2[1] + d2[0];  // = d2[0] + d2[1] (IEEE addition commutes): one copy fewer
  };
  auto contact = [&](std::size_t k, std::size_t i, std::size_t j, const v2d& d, double r2) {
    const double dx = d[0], dy = d[1];
    const double sigma = 0.5 * (diameter[i] + diameter[j]);  // σ_ij, as range2 was made
    const double dist = std::sqrt(r2);
    const double nx = dx / dist, ny = dy / dist;
    double dvx = vx[i] - vx[j];
    if constexpr (Shifted) dvx -= images.vx[code[k]];  // the image above moves with +γ̇L
    const double vn = dvx * nx + (vy[i] - vy[j]) * ny;
    const double overlap = sigma - dist;
    const double f = overlap - zeta * vn;  // eqs. elastic:force + dis:lin, k = 1
    const bool own_i = !Owned || owned.has(i);
    if (own_i) {
      fx[i] += f * nx;
      fy[i] += f * ny;
    }
    if (!Owned || owned.has(j)) {
      fx[j] -= f * nx;
      fy[j] -= f * ny;
    }
    if (!own_i) return;  // another thread's i: that thread counts the pair
    if (overlap > worst * sigma) {
      worst = overlap / sigma;
      worst_particle = static_cast<int>(i);
    }
    if constexpr (Virial) {
      vir += dist * f;
      vir_xy += dx * dy / dist * f;
      ++contacts;
    }
    if constexpr (Track) {
      fresh += touching[k] != previous;
      touching[k] = stamp;
    }
  };
  // An owner-computes thread skips the image pairs of two other threads' particles before
  // loading their positions: every line another core reads costs its owner ~35 ns when its
  // drift next writes it (N = 20000 on 2 threads: ~80 such lines per thread per step, the
  // drift 30 → 22 µs per thread). Nothing of such a pair is this thread's, so the same bits.
  auto neither_owned = [&](std::size_t k) {
    if constexpr (Shifted && Owned) return !owned.has(li[k]) && !owned.has(lj[k]);
    return false;
  };
  // The first block, walked in one pass before anything is known, is short: a small system's
  // list (~700 pairs at N = 256) is only a block or two long.
  constexpr std::size_t block = 512, first_block = 64;
  std::uint16_t hit[block];  // pass one's block offsets of the pairs in contact
  bool two_pass = pass == PairPass::two;
  for (std::size_t base = begin, stop; base < end; base = stop) {
    stop = std::min(end, base + (base == begin ? first_block : block));
    std::size_t hits = 0;
    if (two_pass) {
      for (std::size_t k = base; k < stop; ++k) {
        if (neither_owned(k)) continue;
        v2d d;
        const double r2 = separation(k, static_cast<std::size_t>(li[k]) << 4, static_cast<std::size_t>(lj[k]) << 4, d);
        hit[hits] = static_cast<std::uint16_t>(k - base);
        hits += r2 < cut2[k];
      }
      for (std::size_t h = 0; h < hits; ++h) {
        const std::size_t k = base + hit[h], i = li[k], j = lj[k];
        v2d d;
        const double r2 = separation(k, i << 4, j << 4, d);  // again: the same bits as pass one
        contact(k, i, j, d, r2);
      }
    } else {
#pragma GCC unroll 2
      for (std::size_t k = base; k < stop; ++k) {
        // Byte offsets of the (x, y) pairs: the hot path keeps only these, and the contact path
        // shifts them back (the empty asm hides that oi is li[k] << 4, or GCC keeps a copy of
        // li[k] in a register for the rare contact: three register moves per pair).
        if (neither_owned(k)) continue;
        std::size_t oi = static_cast<std::size_t>(li[k]) << 4, oj = static_cast<std::size_t>(lj[k]) << 4;
        asm("" : "+r"(oi), "+r"(oj));
        v2d d;
        const double r2 = separation(k, oi, oj, d);
        if (r2 < cut2[k]) [[unlikely]] {
          contact(k, oi >> 4, oj >> 4, d, r2);
          ++hits;
        }
      }
    }
    // Two passes from 1/16 of the pairs in contact: at ~4 % (bi φ = 0.80) both ways cost the
    // same, at ~2 % (mono φ = 0.50) two passes are 4–9 % slower, at 37 % ~1.55× faster.
    two_pass = pass == PairPass::two || (pass == PairPass::automatic && hits * 16 > stop - base);
  }
  sums.worst_overlap = worst;
  sums.worst_particle = worst_particle;
  sums.virial_trace += vir;
  sums.virial_xy += vir_xy;
  sums.contacts += contacts;
  sums.new_contacts += fresh;
}

/// Interior pairs [begin, end), then every image pair.
template <bool Virial, bool Track, bool Owned>
PairSums pairs(State& s, const PairStep& ps, std::size_t begin, std::size_t end, const OwnedRange& owned) {
  PairSums sums;
  std::uint8_t* touching = s.list.in_contact.data();
  double* fx = s.fx.data();
  double* fy = s.fy.data();
  pair_range<Virial, Track, false, Owned>(s, touching, ps.zeta, ps.stamp, ps.images, ps.pass, begin, end, fx, fy,
                                          owned, sums);
  pair_range<Virial, Track, true, Owned>(s, touching, ps.zeta, ps.stamp, ps.images, ps.pass, s.list.interior,
                                         s.list.i.size(), fx, fy, owned, sums);
  return sums;
}

template <bool Owned>
PairSums pairs_as(State& s, const PairStep& ps, std::size_t begin, std::size_t end, const OwnedRange& owned) {
  if (ps.virial)
    return ps.track ? pairs<true, true, Owned>(s, ps, begin, end, owned) : pairs<true, false, Owned>(s, ps, begin, end, owned);
  return ps.track ? pairs<false, true, Owned>(s, ps, begin, end, owned) : pairs<false, false, Owned>(s, ps, begin, end, owned);
}

/// Interior pairs [begin, end) and the image pairs: forces on every particle (owned null), or
/// on an owner-computes thread's only.
PairSums list_pairs(State& s, const PairStep& ps, std::size_t begin, std::size_t end, const OwnedRange* owned) {
  return owned ? pairs_as<true>(s, ps, begin, end, *owned) : pairs_as<false>(s, ps, begin, end, OwnedRange{});
}

}  // namespace jamflow::sim::JAMFLOW_PAIR_LOOP_NS
