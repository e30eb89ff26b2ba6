#pragma once
// The pair loop itself, compiled twice: for baseline x86-64 (pair_forces.cpp) and with AVX's
// three-operand encodings (pair_forces_avx.cpp, -mavx, no FMA: the same IEEE operations in the
// same order, so the same bits; pair_forces.cpp picks one at run time). Included only there.
// Contacts are rare (~0.2 per particle at φ = 0.80 against ~3 list pairs per particle), so
// the loop is mostly a distance test and a well-predicted branch: the hot path is two loads of
// byte offsets, one 16-byte load and subtraction of interleaved (x, y) per particle, the squared
// distance against the pair's stored σ_ij², and a branch; contact flags are stamped only
// for pairs in contact (NeighbourList::in_contact). From ~3 % of the pairs in contact (bi
// φ = 0.80 has ~4 %), where that branch is mispredicted often enough, blocks of pairs take two
// passes instead (pair_range).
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
/// particles, and only pairs whose i is owned counted in the sums and stamped); Virial: each
/// pair's virial added into the segment of its i in segment_virial (thread_split.hpp).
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
                double* __restrict segment_virial, const OwnedRange& owned, PairSums& sums) {
  const char* __restrict xy = reinterpret_cast<const char*>(s.xy.data());
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const double* __restrict diameter = s.diameter.data();
  const std::uint32_t* __restrict byte_i = s.list.xy_byte_i.data();
  const std::uint32_t* __restrict byte_j = s.list.xy_byte_j.data();
  const double* __restrict cut2 = s.list.range2.data();
  const std::uint8_t* __restrict code = s.list.image.data();
  double worst = sums.worst_overlap;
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
    if constexpr (Virial) {  // into i's segment: the same sums whichever thread owns it
      double* v = segment_virial + 2 * (i >> virial_segment_shift);
      v[0] += dist * f;
      v[1] += dx * dy / dist * f;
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
    if constexpr (Shifted && Owned) return !owned.has(byte_i[k] >> 4) && !owned.has(byte_j[k] >> 4);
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
      std::size_t k = base;
      if constexpr (!Shifted) {
        // Two pairs at a time: both squared distances in one register (x² + y², the sum of
        // separation(), which adds y² + x²: IEEE addition commutes, so the same values), one
        // compare, both offsets written, each kept by its bit of the mask. Pass one's cost
        // is what made two passes pay only near jamming (N = 20000, φ = 0.80: +3 %).
        typedef long long v2i __attribute__((vector_size(16)));
        for (; k + 1 < stop; k += 2) {
          const v2d d0 = *reinterpret_cast<const v2d*>(xy + byte_i[k]) - *reinterpret_cast<const v2d*>(xy + byte_j[k]);
          const v2d d1 =
              *reinterpret_cast<const v2d*>(xy + byte_i[k + 1]) - *reinterpret_cast<const v2d*>(xy + byte_j[k + 1]);
          const v2d q0 = d0 * d0, q1 = d1 * d1;
          const v2d r2 = __builtin_shuffle(q0, q1, v2i{0, 2}) + __builtin_shuffle(q0, q1, v2i{1, 3});
          v2d c;
          __builtin_memcpy(&c, cut2 + k, sizeof c);  // (k may be odd: an unaligned load)
          const unsigned m = static_cast<unsigned>(__builtin_ia32_movmskpd(reinterpret_cast<v2d>(r2 < c)));
          hit[hits] = static_cast<std::uint16_t>(k - base);
          hits += m & 1;
          hit[hits] = static_cast<std::uint16_t>(k + 1 - base);
          hits += m >> 1;
        }
      }
      for (; k < stop; ++k) {
        if (neither_owned(k)) continue;
        v2d d;
        const double r2 = separation(k, byte_i[k], byte_j[k], d);
        hit[hits] = static_cast<std::uint16_t>(k - base);
        hits += r2 < cut2[k];
      }
      for (std::size_t h = 0; h < hits; ++h) {
        const std::size_t k = base + hit[h];
        v2d d;
        const double r2 = separation(k, byte_i[k], byte_j[k], d);  // again: the same bits as pass one
        contact(k, byte_i[k] >> 4, byte_j[k] >> 4, d, r2);
      }
    } else {
#pragma GCC unroll 2
      for (std::size_t k = base; k < stop; ++k) {
        // The byte offsets of the (x, y) pairs, as the list keeps them; the contact path shifts
        // them back to particle numbers.
        if (neither_owned(k)) continue;
        const std::size_t oi = byte_i[k], oj = byte_j[k];
        v2d d;
        const double r2 = separation(k, oi, oj, d);
        if (r2 < cut2[k]) [[unlikely]] {
          contact(k, oi >> 4, oj >> 4, d, r2);
          ++hits;
        }
      }
    }
    // Two passes from 1/32 of the pairs in contact: at ~4 % (bi φ = 0.80) they are 1–3 % faster,
    // at ~2 % (mono φ = 0.50) ~8 % slower, at 37 % ~1.55× faster.
    two_pass = pass == PairPass::two || (pass == PairPass::automatic && hits * 32 > stop - base);
  }
  sums.worst_overlap = worst;
  sums.worst_particle = worst_particle;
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
                                          ps.segment_virial, owned, sums);
  pair_range<Virial, Track, true, Owned>(s, touching, ps.zeta, ps.stamp, ps.images, ps.pass, s.list.interior,
                                         s.list.size(), fx, fy, ps.segment_virial, owned, sums);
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
