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

template <class T>
void permute(std::vector<T>& v, const std::vector<std::int32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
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

void set_pair_ranges(State& s) {
  NeighbourList& list = s.list;
  list.range2.resize(list.i.size());
  for (std::size_t k = 0; k < list.i.size(); ++k) {
    const double sigma = 0.5 * (s.diameter[list.i[k]] + s.diameter[list.j[k]]);  // as the pair loop computes it
    list.range2[k] = sigma * sigma;
  }
}

namespace {

/// Phase 1 (one thread): contacts by original number, wrap into the box, cell sort.
void prepare_build(State& s, BuildScratch& b) {
  NeighbourList& list = s.list;
  const double L = s.L;
  double dmax = 0;
  for (double d : s.diameter) dmax = std::max(dmax, d);
  list.sigma_max = dmax;
  b.range = dmax + list.skin;

  // Contacts before the rebuild, by original particle number.
  b.touching.clear();
  for (std::size_t k = 0; k < list.i.size(); ++k)
    if (list.touching(k)) b.touching.push_back(pair_key(s.id[list.i[k]], s.id[list.j[k]]));
  std::sort(b.touching.begin(), b.touching.end());

  // Back into the box: the image codes of the new list refer to these boxed positions.
  for (int k = 0; k < s.N; ++k) wrap_into_box(s, k);

  b.nx = static_cast<int>(std::floor(L / b.range));
  b.use_cells = b.nx >= 3;
  if (b.use_cells) {
    CellGrid grid{b.nx, b.nx, L / b.nx};
    b.w = grid.w;
    const int ncell = grid.nx * grid.ny;
    b.cell.resize(s.N);
    std::vector<int> count(ncell + 1, 0);
    for (int k = 0; k < s.N; ++k) ++count[(b.cell[k] = grid.cell_of(s.x[k], s.y[k], L)) + 1];
    for (int c = 0; c < ncell; ++c) count[c + 1] += count[c];
    b.cell_start = count;
    std::vector<std::int32_t> order(s.N);
    for (int k = 0; k < s.N; ++k) order[count[b.cell[k]]++] = k;  // stable counting sort
    for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.diameter}) permute(*v, order);
    permute(s.id, order);
    permute(b.cell, order);
  }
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

/// Phase 3 (one thread): the parts joined in chunk order (the same list for any number of
/// chunks), pair ranges, contact flags carried over, drift accumulators reset.
void finish_build(State& s, BuildScratch& b) {
  NeighbourList& list = s.list;
  list.i.clear(), list.j.clear();  // keeps the capacity: the list's size changes little between builds
  for (const auto& part : b.parts) {
    list.i.insert(list.i.end(), part.i.begin(), part.i.end());
    list.j.insert(list.j.end(), part.j.begin(), part.j.end());
  }
  list.interior = list.i.size();
  list.image.assign(list.interior, own_image);
  for (const auto& part : b.parts) {
    list.i.insert(list.i.end(), part.bi.begin(), part.bi.end());
    list.j.insert(list.j.end(), part.bj.begin(), part.bj.end());
    list.image.insert(list.image.end(), part.bcode.begin(), part.bcode.end());
  }
  // Capacity left from a longer list (e.g. of the preparation) is memory the run never uses.
  if (list.i.capacity() > list.i.size() + list.i.size() / 4)
    list.i.shrink_to_fit(), list.j.shrink_to_fit(), list.image.shrink_to_fit();
  set_pair_ranges(s);
  list.in_contact.assign(list.i.size(), 0);
  if (!b.touching.empty())
    for (std::size_t k = 0; k < list.i.size(); ++k)
      if (std::binary_search(b.touching.begin(), b.touching.end(), pair_key(s.id[list.i[k]], s.id[list.j[k]])))
        list.in_contact[k] = list.contact_stamp;
  std::fill(s.ux.begin(), s.ux.end(), 0.0);
  std::fill(s.uy.begin(), s.uy.end(), 0.0);
  list.strain_since_build = 0;
  list.max_drift2 = 0;
  list.offset_wraps = 0;
  ++list.builds;
}

}  // namespace

void build_neighbour_list_in_team(State& s, BuildScratch& b) {
#pragma omp single
  {
    prepare_build(s, b);
    b.parts.resize(static_cast<std::size_t>(omp_get_num_threads()));
  }
  const int chunks = static_cast<int>(b.parts.size());
#pragma omp for schedule(static, 1)
  for (int c = 0; c < chunks; ++c)
    scan_pairs(s, b, static_cast<int>(static_cast<long long>(s.N) * c / chunks),
               static_cast<int>(static_cast<long long>(s.N) * (c + 1) / chunks), b.parts[c]);
#pragma omp single
  finish_build(s, b);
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
