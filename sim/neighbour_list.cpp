// Cell-list construction of the half Verlet list across Lees–Edwards images.

#include "sim/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "sim/lees_edwards_box.hpp"

namespace jamflow::sim {
namespace {

std::uint64_t pair_key(std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

struct CellGrid {
  int nx = 0, ny = 0;
  double w = 0;  // cell side (nx == ny: the box is square)
  int cell_of(double x, double y, double L) const {
    int cx = static_cast<int>(x / w), cy = static_cast<int>((y + 0.5 * L) / w);
    cx = std::clamp(cx, 0, nx - 1);
    cy = std::clamp(cy, 0, ny - 1);
    return cy * nx + cx;
  }
};

}  // namespace

namespace {
/// σ_ij² of a pair, as the pair loop compares it (one formula for builds and restores).
double range2_of(const State& s, std::int32_t i, std::int32_t j) {
  const double sigma = 0.5 * (s.diameter[i] + s.diameter[j]);
  return sigma * sigma;
}
}  // namespace

void set_pair_ranges(State& s) {
  NeighbourList& list = s.list;
  list.range2.resize(list.i.size());
  for (std::size_t k = 0; k < list.i.size(); ++k) list.range2[k] = range2_of(s, list.i[k], list.j[k]);
}

namespace {

/// Phase 1 (one thread): the contact range, the contacts before the rebuild by original
/// particle number, the cell grid.
void prepare_build(State& s, BuildScratch& b) {
  NeighbourList& list = s.list;
  double dmax = 0;
  for (double d : s.diameter) dmax = std::max(dmax, d);
  list.sigma_max = dmax;
  b.range = dmax + list.skin;
  b.touching.clear();
  for (std::size_t k = 0; k < list.i.size(); ++k)
    if (list.touching(k)) b.touching.push_back(pair_key(s.id[list.i[k]], s.id[list.j[k]]));
  std::sort(b.touching.begin(), b.touching.end());
  b.nx = static_cast<int>(std::floor(s.L / b.range));
  b.use_cells = b.nx >= 3;
  b.w = s.L / b.nx;
  b.cell.resize(s.N);
}

/// Phase 2 (particles [k0, k1), any thread): back into the box (the image codes of the new
/// list refer to these boxed positions), and each particle's cell.
void box_and_cell(State& s, BuildScratch& b, int k0, int k1) {
  const CellGrid grid{b.nx, b.nx, b.w};
  for (int k = k0; k < k1; ++k) {
    wrap_into_box(s, k);
    if (b.use_cells) b.cell[k] = grid.cell_of(s.x[k], s.y[k], s.L);
  }
}

/// Phase 3 (one thread): a stable counting sort of the particles by cell.
void sort_by_cell(const State& s, BuildScratch& b) {
  const int ncell = b.nx * b.nx;
  std::vector<int> count(ncell + 1, 0);
  for (int k = 0; k < s.N; ++k) ++count[b.cell[k] + 1];
  for (int c = 0; c < ncell; ++c) count[c + 1] += count[c];
  b.cell_start = count;
  b.order.resize(s.N);
  for (int k = 0; k < s.N; ++k) b.order[count[b.cell[k]]++] = k;
}

/// Phase 4 (positions [k0, k1) of the new order, any thread): the arrays gathered into the
/// new order (swapped in by swap_sorted).
void gather_sorted(const State& s, BuildScratch& b, int k0, int k1) {
  const std::vector<double>* from[] = {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.diameter};
  for (int a = 0; a < 7; ++a)
    for (int k = k0; k < k1; ++k) b.sorted[a][k] = (*from[a])[b.order[k]];
  for (int k = k0; k < k1; ++k) b.sorted_id[k] = s.id[b.order[k]], b.sorted_cell[k] = b.cell[b.order[k]];
}

void swap_sorted(State& s, BuildScratch& b) {
  std::vector<double>* to[] = {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.diameter};
  for (int a = 0; a < 7; ++a) to[a]->swap(b.sorted[a]);
  s.id.swap(b.sorted_id);
  b.cell.swap(b.sorted_cell);
}

/// Phase 2 (any thread): the pairs (a, b > a) of particles a in [a0, a1), those seeing b
/// itself and those seeing an image kept apart, in the order of a.
void scan_pairs(const State& s, const BuildScratch& b, int a0, int a1, BuildScratch::Part& out) {
  const double L = s.L, inv_L = 1.0 / L, skin = s.list.skin;
  out.i.clear(), out.j.clear(), out.bi.clear(), out.bj.clear(), out.bcode.clear();
  // b seen through the image s_y boxes up and s_x boxes right: the pair vector in the order of
  // operations of nearest_image (so the same bits), and its image code.
  auto consider = [&](int p, int q, double sy, double sx) {
    double dy = s.y[p] - s.y[q];
    dy -= sy * L;
    double dx = s.x[p] - s.x[q] - sy * s.offset;
    dx -= L * sx;
    const double cut = 0.5 * (s.diameter[p] + s.diameter[q]) + skin;
    if (dx * dx + dy * dy < cut * cut) {
      const auto code = static_cast<std::uint8_t>(5 * (static_cast<int>(sy) + 1) + (static_cast<int>(sx) + 2));
      if (code == own_image) {
        out.i.push_back(p);
        out.j.push_back(q);
      } else {
        out.bi.push_back(p);
        out.bj.push_back(q);
        out.bcode.push_back(code);
      }
    }
  };
  if (!b.use_cells) {
    for (int p = a0; p < a1; ++p)
      for (int q = p + 1; q < s.N; ++q) {
        const PairVector r = nearest_image(s.x[p], s.y[p], s.x[q], s.y[q], L, inv_L, s.offset);
        consider(p, q, r.shift, r.shift_x);
      }
    return;
  }
  // Each cell of a's 3 × 3 stencil is visited once (nx, ny >= 3) and a pair within range of
  // a cell-list neighbour is seen only through the image the visit implies (range <= L/3),
  // so that image is the nearest one: no rounding per candidate.
  const int nx = b.nx, ny = b.nx;
  for (int p = a0; p < a1; ++p) {
    const int cy = b.cell[p] / nx;
    for (int drow = -1; drow <= 1; ++drow) {
      int row = cy + drow;
      double shift = 0;  // which image of the row: its x positions appear displaced by shift δ
      if (row < 0) row += ny, shift = -1;
      if (row >= ny) row -= ny, shift = 1;
      // Columns whose image (x + shift δ) can lie within `range` of x_a.
      const double xc = s.x[p] - shift * s.offset;
      const int c0 = static_cast<int>(std::floor((xc - b.range) / b.w));
      const int c1 = static_cast<int>(std::floor((xc + b.range) / b.w));
      for (int c = c0; c <= c1; ++c) {
        const int col = ((c % nx) + nx) % nx;
        const double sx = static_cast<double>((c - col) / nx);
        const int id = row * nx + col;
        for (int q = std::max(b.cell_start[id], p + 1); q < b.cell_start[id + 1]; ++q) consider(p, q, shift, sx);
      }
    }
  }
}

/// Phase 6 (one thread): where each part goes in the list (interior pairs of every part,
/// then the image pairs: the same list for any number of chunks), and the list's size.
void place_parts(State& s, BuildScratch& b) {
  NeighbourList& list = s.list;
  std::size_t at = 0;
  for (auto& part : b.parts) part.at = at, at += part.i.size();
  list.interior = at;
  for (auto& part : b.parts) part.bat = at, at += part.bi.size();
  // Capacity left from a longer list (e.g. of the preparation) is memory the run never uses;
  // reserve first, or resize would double the capacity when the list grows.
  auto fit = [at](auto& v) {
    if (v.capacity() > at + at / 4) v = {};
    v.reserve(at);
    v.resize(at);
  };
  fit(list.i), fit(list.j), fit(list.image), fit(list.range2), fit(list.in_contact);
}

/// Phase 7 (part c, any thread): its pairs copied into place with their σ_ij² and the
/// contact flags carried over from the old list.
void copy_part(State& s, const BuildScratch& b, const BuildScratch::Part& part) {
  NeighbourList& list = s.list;
  auto put = [&](std::size_t k, std::int32_t i, std::int32_t j, std::uint8_t code) {
    list.i[k] = i, list.j[k] = j, list.image[k] = code;
    list.range2[k] = range2_of(s, i, j);
    list.in_contact[k] = !b.touching.empty() && std::binary_search(b.touching.begin(), b.touching.end(),
                                                                   pair_key(s.id[i], s.id[j]))
                             ? list.contact_stamp
                             : 0;
  };
  for (std::size_t k = 0; k < part.i.size(); ++k) put(part.at + k, part.i[k], part.j[k], own_image);
  for (std::size_t k = 0; k < part.bi.size(); ++k) put(part.bat + k, part.bi[k], part.bj[k], part.bcode[k]);
}

/// Phase 8 (one thread): the drift accumulators reset.
void finish_build(State& s) {
  NeighbourList& list = s.list;
  std::fill(s.ux.begin(), s.ux.end(), 0.0);
  std::fill(s.uy.begin(), s.uy.end(), 0.0);
  list.strain_since_build = 0;
  list.max_drift2 = 0;
  list.offset_wraps = 0;
  ++list.builds;
}

}  // namespace

void build_neighbour_list_in_team(State& s, BuildScratch& b) {
  // Every phase that touches each particle or pair once is cut into one chunk per thread;
  // only the contact keys, the counting sort and the placing of the parts are serial.
#pragma omp single
  {
    prepare_build(s, b);
    b.parts.resize(static_cast<std::size_t>(omp_get_num_threads()));
  }
  const int chunks = static_cast<int>(b.parts.size());
  auto lo = [&](int c) { return static_cast<int>(static_cast<long long>(s.N) * c / chunks); };
#pragma omp for schedule(static, 1)
  for (int c = 0; c < chunks; ++c) box_and_cell(s, b, lo(c), lo(c + 1));
  if (b.use_cells) {
#pragma omp single
    {
      sort_by_cell(s, b);
      for (auto& v : b.sorted) v.resize(s.N);
      b.sorted_id.resize(s.N), b.sorted_cell.resize(s.N);
    }
#pragma omp for schedule(static, 1)
    for (int c = 0; c < chunks; ++c) gather_sorted(s, b, lo(c), lo(c + 1));
#pragma omp single
    swap_sorted(s, b);
  }
#pragma omp for schedule(static, 1)
  for (int c = 0; c < chunks; ++c) scan_pairs(s, b, lo(c), lo(c + 1), b.parts[c]);
#pragma omp single
  place_parts(s, b);
#pragma omp for schedule(static, 1)
  for (int c = 0; c < chunks; ++c) copy_part(s, b, b.parts[c]);
#pragma omp single
  finish_build(s);
}

void build_neighbour_list(State& s) {
  BuildScratch b;
  build_neighbour_list_in_team(s, b);
}

std::vector<std::pair<int, int>> brute_force_pairs(const State& s, double extra) {
  std::vector<std::pair<int, int>> out;
  // Every image: j + (a, b) boxes, with the row shift b carrying the offset b δ.
  for (int a = 0; a < s.N; ++a)
    for (int b = a + 1; b < s.N; ++b) {
      const double cut = 0.5 * (s.diameter[a] + s.diameter[b]) + extra;
      bool found = false;
      for (int sy = -1; sy <= 1 && !found; ++sy)
        for (int sx = -2; sx <= 2 && !found; ++sx) {
          const double dx = s.x[a] - (s.x[b] + sy * s.offset + sx * s.L);
          const double dy = s.y[a] - (s.y[b] + sy * s.L);
          found = dx * dx + dy * dy < cut * cut;
        }
      if (found) out.emplace_back(a, b);
    }
  return out;
}

}  // namespace jamflow::sim
