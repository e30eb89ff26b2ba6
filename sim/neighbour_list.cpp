// Cell-list construction of the half Verlet list across Lees–Edwards images.

#include "sim/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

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

void build_neighbour_list(State& s) {
  NeighbourList& list = s.list;
  const double L = s.L, inv_L = 1.0 / L;
  double dmax = 0;
  for (double d : s.diameter) dmax = std::max(dmax, d);
  list.sigma_max = dmax;
  const double range = dmax + list.skin;

  // Contacts before the rebuild, by original particle number.
  std::vector<std::uint64_t> touching;
  for (std::size_t k = 0; k < list.i.size(); ++k)
    if (list.touching(k)) touching.push_back(pair_key(s.id[list.i[k]], s.id[list.j[k]]));
  std::sort(touching.begin(), touching.end());

  // Back into the box: the image codes of the new list refer to these boxed positions.
  for (int k = 0; k < s.N; ++k) wrap_into_box(s, k);

  CellGrid grid;
  grid.nx = grid.ny = static_cast<int>(std::floor(L / range));
  const bool use_cells = grid.nx >= 3;
  std::vector<int> cell_start;
  std::vector<int> cell;
  if (use_cells) {
    grid.w = L / grid.nx;
    const int ncell = grid.nx * grid.ny;
    cell.resize(s.N);
    std::vector<int> count(ncell + 1, 0);
    for (int k = 0; k < s.N; ++k) ++count[(cell[k] = grid.cell_of(s.x[k], s.y[k], L)) + 1];
    for (int c = 0; c < ncell; ++c) count[c + 1] += count[c];
    cell_start = count;
    std::vector<std::int32_t> order(s.N);
    for (int k = 0; k < s.N; ++k) order[count[cell[k]]++] = k;  // stable counting sort
    for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.diameter}) permute(*v, order);
    permute(s.id, order);
    permute(cell, order);
  }

  // Pairs seeing j itself first, then those across a boundary (their image shift is needed).
  std::vector<std::int32_t> bi, bj;
  std::vector<std::uint8_t> bcode;
  bi.reserve(list.i.size() - list.interior + 64);
  bj.reserve(list.i.size() - list.interior + 64);
  bcode.reserve(list.i.size() - list.interior + 64);
  list.i.clear();  // keeps the capacity: the list's size changes little between builds
  list.j.clear();
  // b seen through the image s_y boxes up and s_x boxes right: the pair vector in the order of
  // operations of nearest_image (so the same bits), and its image code.
  auto consider = [&](int a, int b, double sy, double sx) {
    double dy = s.y[a] - s.y[b];
    dy -= sy * L;
    double dx = s.x[a] - s.x[b] - sy * s.offset;
    dx -= L * sx;
    const double cut = 0.5 * (s.diameter[a] + s.diameter[b]) + list.skin;
    if (dx * dx + dy * dy < cut * cut) {
      const auto code = static_cast<std::uint8_t>(5 * (static_cast<int>(sy) + 1) + (static_cast<int>(sx) + 2));
      if (code == own_image) {
        list.i.push_back(a);
        list.j.push_back(b);
      } else {
        bi.push_back(a);
        bj.push_back(b);
        bcode.push_back(code);
      }
    }
  };
  if (use_cells) {
    // Each cell of a's 3 × 3 stencil is visited once (nx, ny >= 3) and a pair within range of
    // a cell-list neighbour is seen only through the image the visit implies (range <= L/3),
    // so that image is the nearest one: no rounding per candidate.
    for (int a = 0; a < s.N; ++a) {
      const int cy = cell[a] / grid.nx;
      for (int drow = -1; drow <= 1; ++drow) {
        int row = cy + drow;
        double shift = 0;  // which image of the row: its x positions appear displaced by shift δ
        if (row < 0) row += grid.ny, shift = -1;
        if (row >= grid.ny) row -= grid.ny, shift = 1;
        // Columns whose image (x + shift δ) can lie within `range` of x_a.
        const double xc = s.x[a] - shift * s.offset;
        const int c0 = static_cast<int>(std::floor((xc - range) / grid.w));
        const int c1 = static_cast<int>(std::floor((xc + range) / grid.w));
        for (int c = c0; c <= c1; ++c) {
          const int col = ((c % grid.nx) + grid.nx) % grid.nx;
          const double sx = static_cast<double>((c - col) / grid.nx);
          const int id = row * grid.nx + col;
          for (int b = std::max(cell_start[id], a + 1); b < cell_start[id + 1]; ++b) consider(a, b, shift, sx);
        }
      }
    }
  } else {
    for (int a = 0; a < s.N; ++a)
      for (int b = a + 1; b < s.N; ++b) {
        const PairVector r = nearest_image(s.x[a], s.y[a], s.x[b], s.y[b], L, inv_L, s.offset);
        consider(a, b, r.shift, r.shift_x);
      }
  }
  list.interior = list.i.size();
  list.i.insert(list.i.end(), bi.begin(), bi.end());
  list.j.insert(list.j.end(), bj.begin(), bj.end());
  list.image.assign(list.interior, own_image);
  list.image.insert(list.image.end(), bcode.begin(), bcode.end());
  set_pair_ranges(s);
  list.in_contact.assign(list.i.size(), 0);
  if (!touching.empty())
    for (std::size_t k = 0; k < list.i.size(); ++k)
      if (std::binary_search(touching.begin(), touching.end(), pair_key(s.id[list.i[k]], s.id[list.j[k]])))
        list.in_contact[k] = list.contact_stamp;
  std::fill(s.ux.begin(), s.ux.end(), 0.0);
  std::fill(s.uy.begin(), s.uy.end(), 0.0);
  list.strain_since_build = 0;
  list.max_drift2 = 0;
  list.offset_wraps = 0;
  ++list.builds;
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
