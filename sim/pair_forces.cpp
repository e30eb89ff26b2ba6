// The pair loop. Contacts are rare (~0.2 per particle at φ = 0.80 against ~3 list pairs per
// particle), so the loop is mostly a distance test and a well-predicted branch. Pairs inside
// the box come first and need no image shift; the few across a boundary follow.

#include "sim/pair_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sim/lees_edwards_box.hpp"

namespace jamflow::sim {
namespace {

/// Pairs [begin, end) of the list, forces added into fx, fy. Shifted: the pairs see an
/// image of j (code != own_image), displaced as ImageTable says.
template <bool Virial, bool Track, bool Shifted>
void pair_range(const State& s, std::uint8_t* __restrict touching, double zeta, const ImageTable& images,
                std::size_t begin, std::size_t end, double* __restrict fx, double* __restrict fy, PairSums& sums) {
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const std::uint32_t* __restrict li = reinterpret_cast<const std::uint32_t*>(s.list.i.data());
  const std::uint32_t* __restrict lj = reinterpret_cast<const std::uint32_t*>(s.list.j.data());
  const double* __restrict sig = s.list.sigma.data();
  const std::uint8_t* __restrict code = s.list.image.data();
  double worst = sums.worst_overlap, vir = 0, vir_xy = 0;
  long long contacts = 0, fresh = 0;
  int worst_particle = sums.worst_particle;
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t i = li[k], j = lj[k];
    double dx = x[i] - x[j], dy = y[i] - y[j];
    if constexpr (Shifted) dx -= images.x[code[k]], dy -= images.y[code[k]];
    const double r2 = dx * dx + dy * dy;
    const double sigma = sig[k];
    if (r2 < sigma * sigma) {
      const double dist = std::sqrt(r2);
      const double nx = dx / dist, ny = dy / dist;
      double dvx = vx[i] - vx[j];
      if constexpr (Shifted) dvx -= images.vx[code[k]];  // the image above moves with +γ̇L
      const double vn = dvx * nx + (vy[i] - vy[j]) * ny;
      const double overlap = sigma - dist;
      const double f = overlap - zeta * vn;  // eqs. elastic:force + dis:lin, k = 1
      fx[i] += f * nx;
      fy[i] += f * ny;
      fx[j] -= f * nx;
      fy[j] -= f * ny;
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
        if (!touching[k]) {
          touching[k] = 1;
          ++fresh;
        }
      }
    } else if constexpr (Track) {
      touching[k] = 0;
    }
  }
  sums.worst_overlap = worst;
  sums.worst_particle = worst_particle;
  sums.virial_trace += vir;
  sums.virial_xy += vir_xy;
  sums.contacts += contacts;
  sums.new_contacts += fresh;
}

/// Chunk c of `chunks` of both segments (interior, then shifted).
template <bool Virial, bool Track>
PairSums chunk(State& s, double zeta, const ImageTable& images, int c, int chunks, double* fx, double* fy) {
  PairSums sums;
  const std::size_t n_in = s.list.interior, n_out = s.list.i.size() - n_in;
  std::uint8_t* touching = s.list.in_contact.data();
  pair_range<Virial, Track, false>(s, touching, zeta, images, n_in * c / chunks, n_in * (c + 1) / chunks, fx, fy,
                                   sums);
  pair_range<Virial, Track, true>(s, touching, zeta, images, n_in + n_out * c / chunks,
                                  n_in + n_out * (c + 1) / chunks, fx, fy, sums);
  return sums;
}

template <bool Virial, bool Track>
PairSums pair_loop(State& s, const SpringDashpot& law) {
  const ImageTable images(s.L, s.offset + static_cast<double>(s.list.offset_wraps) * s.L, s.gamma_dot);
  const int chunks = s.threads;
  if (chunks <= 1) {
    std::fill(s.fx.begin(), s.fx.end(), 0.0);
    std::fill(s.fy.begin(), s.fy.end(), 0.0);
    return chunk<Virial, Track>(s, law.zeta, images, 0, 1, s.fx.data(), s.fy.data());
  }
  // A fixed number of chunks (= threads), each with its own force buffer, reduced in chunk
  // order: bit-identical for a given thread count whatever thread runs which chunk.
  const std::size_t n = static_cast<std::size_t>(s.N);
  s.thread_fx.resize(n * chunks);
  s.thread_fy.resize(n * chunks);
  std::vector<PairSums> part(chunks);
#pragma omp parallel for schedule(static, 1) num_threads(chunks)
  for (int c = 0; c < chunks; ++c) {
    double* bx = s.thread_fx.data() + c * n;
    double* by = s.thread_fy.data() + c * n;
    std::fill(bx, bx + n, 0.0);
    std::fill(by, by + n, 0.0);
    part[c] = chunk<Virial, Track>(s, law.zeta, images, c, chunks, bx, by);
  }
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  const double* __restrict bx = s.thread_fx.data();
  const double* __restrict by = s.thread_fy.data();
#pragma omp parallel for simd num_threads(chunks)
  for (std::size_t k = 0; k < n; ++k) {
    double ax = 0, ay = 0;
    for (int c = 0; c < chunks; ++c) ax += bx[c * n + k], ay += by[c * n + k];
    fx[k] = ax;
    fy[k] = ay;
  }
  PairSums sums;
  for (const PairSums& p : part) {
    sums.virial_trace += p.virial_trace;
    sums.virial_xy += p.virial_xy;
    sums.contacts += p.contacts;
    sums.new_contacts += p.new_contacts;
    if (p.worst_overlap > sums.worst_overlap) sums.worst_overlap = p.worst_overlap, sums.worst_particle = p.worst_particle;
  }
  return sums;
}

}  // namespace

PairSums compute_pair_forces(State& s, const SpringDashpot& law, bool virial, bool track) {
  if (virial) return track ? pair_loop<true, true>(s, law) : pair_loop<true, false>(s, law);
  return track ? pair_loop<false, true>(s, law) : pair_loop<false, false>(s, law);
}

}  // namespace jamflow::sim
