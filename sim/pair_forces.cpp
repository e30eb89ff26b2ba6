// The pair loop. Contacts are rare (~0.2 per particle at φ = 0.80 against ~3 list pairs per
// particle), so the loop is mostly a distance test and a well-predicted branch.

#include "sim/pair_forces.hpp"

#include <algorithm>
#include <cmath>

#include "sim/lees_edwards_box.hpp"

namespace jamflow::sim {
namespace {

/// Pairs [begin, end) of the list, forces added into fx, fy.
template <bool Virial, bool Track>
PairSums pair_range(State& s, const SpringDashpot& law, std::size_t begin, std::size_t end, double* __restrict fx,
                    double* __restrict fy) {
  PairSums sums;
  const ImageTable images(s.L, s.offset + static_cast<double>(s.list.offset_wraps) * s.L, s.gamma_dot);
  const double zeta = law.zeta;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const double* __restrict diam = s.diameter.data();
  const std::int32_t* __restrict li = s.list.i.data();
  const std::int32_t* __restrict lj = s.list.j.data();
  const std::uint8_t* __restrict code = s.list.image.data();
  std::uint8_t* __restrict touching = s.list.in_contact.data();
  for (std::size_t k = begin; k < end; ++k) {
    const int i = li[k], j = lj[k], c = code[k];
    const double dx = x[i] - x[j] - images.x[c], dy = y[i] - y[j] - images.y[c];
    const double r2 = dx * dx + dy * dy;
    const double sigma = 0.5 * (diam[i] + diam[j]);
    if (r2 < sigma * sigma) {
      const double dist = std::sqrt(r2);
      const double nx = dx / dist, ny = dy / dist;
      // The image of j above moves with +γ̇L in x (DESIGN.md §1).
      const double vn = (vx[i] - vx[j] - images.vx[c]) * nx + (vy[i] - vy[j]) * ny;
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
        sums.virial_xy += dx * dy / dist * f;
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

template <bool Virial, bool Track>
PairSums pair_loop(State& s, const SpringDashpot& law) {
  const std::size_t npairs = s.list.i.size();
  const int chunks = s.threads;
  if (chunks <= 1) {
    std::fill(s.fx.begin(), s.fx.end(), 0.0);
    std::fill(s.fy.begin(), s.fy.end(), 0.0);
    return pair_range<Virial, Track>(s, law, 0, npairs, s.fx.data(), s.fy.data());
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
    part[c] = pair_range<Virial, Track>(s, law, npairs * c / chunks, npairs * (c + 1) / chunks, bx, by);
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
