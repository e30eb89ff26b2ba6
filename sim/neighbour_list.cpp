// Cell-list construction of the half Verlet list across Lees–Edwards images.

#include "sim/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

#include "sim/avx_clones.hpp"
#include "sim/lees_edwards_box.hpp"

namespace jamflow::sim {
namespace {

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
  list.range2.resize(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) list.range2[k] = range2_of(s, list.i(k), list.j(k));
}

namespace {

/// Phase 1 (one thread): the contact range, the cell grid.
void prepare_build(State& s, BuildScratch& b, int chunks) {
  NeighbourList& list = s.list;
  double dmax = 0;
  for (double d : s.diameter) dmax = std::max(dmax, d);
  list.sigma_max = dmax;
  b.range = dmax + list.skin;
  b.nx = static_cast<int>(std::floor(s.L / b.range));
  b.use_cells = b.nx >= 3;
  b.w = s.L / b.nx;
  b.cell.resize(s.N);
  b.parts.resize(static_cast<std::size_t>(chunks));
}

/// Phase 1b (chunk c, particles [p0, p1), any thread): the old list's touching pairs whose i is
/// in [p0, p1), by their particles' current numbers. Each of the list's two segments (interior,
/// image) is sorted by i, as builds leave it (assign_thread_pairs relies on it too), so the
/// chunk's pairs are a run of each, and their contact flags were stamped by the thread that owns
/// i: read by that thread only, where one thread reading every flag held a thread's lines shared
/// (its next build, copying its pairs, then paid for each of them: at N = 20000, 350 against 130
/// kcycles). The first and last chunk take their segments' ends without a search, so a build of
/// one chunk reads a list in any order.
void collect_old_contacts(const State& s, BuildScratch& b, int c, int chunks, std::int32_t p0, std::int32_t p1) {
  const NeighbourList& list = s.list;
  BuildScratch::Part& part = b.parts[c];
  part.touching_i.clear(), part.touching_j.clear();
  for (const auto& [begin, end] : {std::pair{std::size_t{0}, list.interior}, std::pair{list.interior, list.size()}}) {
    const std::size_t k0 = c == 0 ? begin : list.first_pair_from(begin, end, p0),
                      k1 = c + 1 == chunks ? end : list.first_pair_from(begin, end, p1);
    for (std::size_t k = k0; k < k1; ++k)
      if (list.touching(k)) part.touching_i.push_back(list.i(k)), part.touching_j.push_back(list.j(k));
  }
}

/// Phase 2 (particles [k0, k1), any thread): back into the box (the image codes of the new
/// list refer to these boxed positions), and each particle's cell.
void box_and_cell(State& s, BuildScratch& b, int k0, int k1) {
  const CellGrid grid{b.nx, b.nx, b.w};
  for (int k = k0; k < k1; ++k) {
    wrap_into_box(s, k);
    if (b.use_cells) b.cell[k] = grid.cell_of(s.x(k), s.y(k), s.L);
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
  const ParticleArray* from[] = {&s.vx, &s.vy, &s.fx, &s.fy, &s.diameter};
  for (int a = 0; a < 5; ++a)
    for (int k = k0; k < k1; ++k) b.sorted[a][k] = (*from[a])[b.order[k]];
  for (int k = k0; k < k1; ++k) b.sorted_xy[2 * k] = s.x(b.order[k]), b.sorted_xy[2 * k + 1] = s.y(b.order[k]);
  for (int k = k0; k < k1; ++k) b.sorted_id[k] = s.id[b.order[k]], b.sorted_cell[k] = b.cell[b.order[k]];
}

/// Phase 5 (one thread): the old contacts as rows of the new order (counting sort by the lower
/// new number), so that copy_part looks a pair up among the few partners of its first particle.
void index_old_contacts(const State& s, BuildScratch& b) {
  std::vector<std::int32_t> new_of_old(b.use_cells ? s.N : 0);
  for (int k = 0; k < static_cast<int>(new_of_old.size()); ++k) new_of_old[b.order[k]] = k;
  auto renumbered = [&](std::int32_t p) { return b.use_cells ? new_of_old[p] : p; };
  b.contact_start.assign(s.N + 1, 0);
  std::size_t contacts = 0;
  for (BuildScratch::Part& part : b.parts) {
    for (std::size_t t = 0; t < part.touching_i.size(); ++t) {
      std::int32_t p = renumbered(part.touching_i[t]), q = renumbered(part.touching_j[t]);
      if (p > q) std::swap(p, q);
      part.touching_i[t] = p, part.touching_j[t] = q;
      ++b.contact_start[p + 1];
    }
    contacts += part.touching_i.size();
  }
  for (int p = 0; p < s.N; ++p) b.contact_start[p + 1] += b.contact_start[p];
  b.contact_partner.resize(contacts);
  std::vector<std::int32_t> next(b.contact_start.begin(), b.contact_start.end() - 1);
  for (const BuildScratch::Part& part : b.parts)
    for (std::size_t t = 0; t < part.touching_i.size(); ++t) b.contact_partner[next[part.touching_i[t]]++] = part.touching_j[t];
}

bool was_touching(const BuildScratch& b, std::int32_t p, std::int32_t q) {
  if (p > q) std::swap(p, q);
  for (std::int32_t t = b.contact_start[p]; t < b.contact_start[p + 1]; ++t)
    if (b.contact_partner[t] == q) return true;
  return false;
}

void swap_sorted(State& s, BuildScratch& b) {
  ParticleArray* to[] = {&s.vx, &s.vy, &s.fx, &s.fy, &s.diameter};
  for (int a = 0; a < 5; ++a) to[a]->swap(b.sorted[a]);
  s.xy.swap(b.sorted_xy);
  s.id.swap(b.sorted_id);
  b.cell.swap(b.sorted_cell);
}

/// Where a scan appends the pairs one image of a row gives: p and q stored for every
/// candidate, the count advanced only when it is in range (no branch on the distance test,
/// which a third of the candidates pass).
struct PairSink {
  std::vector<std::int32_t>&i, &j;
  std::size_t n = 0;
  /// Room for `more` candidates (the vectors are sized ahead of the count; finish() trims).
  void make_room(std::size_t more) {
    if (i.size() >= n + more) return;
    const std::size_t size = std::max(2 * i.size(), n + more + 256);
    i.resize(size), j.resize(size);
  }
  void finish() { i.resize(n), j.resize(n); }
};

/// Phase 6 (particles [a0, a1), any thread): the pairs (a, b > a) of particles a in [a0, a1),
/// those seeing b itself and those seeing an image kept apart, in the order of a.
/// An AVX clone where the CPU has it: baseline x86-64 has no SSE4.1 roundsd, so each of the
/// scan's std::floor calls (two per stencil row) was a dozen instructions.
JAMFLOW_AVX_CLONE void scan_pairs(const State& s, const BuildScratch& b, int a0, int a1, BuildScratch::Part& out) {
  const double L = s.L, inv_L = 1.0 / L, skin = s.list.skin;
  out.i.clear(), out.j.clear(), out.bi.clear(), out.bj.clear(), out.bcode.clear();
  // b seen through the image s_y boxes up and s_x boxes right: the pair vector in the order of
  // operations of nearest_image (so the same bits), and its image code.
  auto in_range = [&](int p, int q, double sy, double sx) {
    double dy = s.y(p) - s.y(q);
    dy -= sy * L;
    double dx = s.x(p) - s.x(q) - sy * s.offset;
    dx -= L * sx;
    const double cut = 0.5 * (s.diameter[p] + s.diameter[q]) + skin;
    return dx * dx + dy * dy < cut * cut;
  };
  auto code_of = [](double sy, double sx) {
    return static_cast<std::uint8_t>(5 * (static_cast<int>(sy) + 1) + (static_cast<int>(sx) + 2));
  };
  if (!b.use_cells) {
    for (int p = a0; p < a1; ++p)
      for (int q = p + 1; q < s.N; ++q) {
        const PairVector r = nearest_image(s.x(p), s.y(p), s.x(q), s.y(q), L, inv_L, s.offset);
        if (!in_range(p, q, r.shift, r.shift_x)) continue;
        const std::uint8_t code = code_of(r.shift, r.shift_x);
        if (code == own_image) {
          out.i.push_back(p), out.j.push_back(q);
        } else {
          out.bi.push_back(p), out.bj.push_back(q), out.bcode.push_back(code);
        }
      }
    return;
  }
  PairSink interior{out.i, out.j}, image{out.bi, out.bj};
  // Candidates q in [q0, q1) of one image (sy, sx) of a row.
  auto scan = [&](int p, int q0, int q1, double sy, double sx) {
    if (q0 >= q1) return;
    const std::uint8_t code = code_of(sy, sx);
    PairSink& sink = code == own_image ? interior : image;
    sink.make_room(static_cast<std::size_t>(q1 - q0));
    std::int32_t* __restrict pi = sink.i.data();
    std::int32_t* __restrict pj = sink.j.data();
    std::size_t n = sink.n;
    for (int q = q0; q < q1; ++q) {
      pi[n] = p, pj[n] = q;
      n += in_range(p, q, sy, sx);
    }
    if (code != own_image) out.bcode.insert(out.bcode.end(), n - sink.n, code);
    sink.n = n;
  };
  // Each cell of a's 3 × 3 stencil is visited once (nx, ny >= 3) and a pair within range of
  // a cell-list neighbour is seen only through the image the visit implies (range <= L/3),
  // so that image is the nearest one: no rounding per candidate.
  // No integer division in this loop (ten per particle cost 17 % of the scan): particles
  // come in cell order, so the row only ever steps up, and a column leaves [0, nx) by less than
  // two widths of the grid (|x − shift δ| < 2L, range < L/3).
  const int nx = b.nx, ny = b.nx;
  int cy = a0 < a1 ? b.cell[a0] / nx : 0;
  for (int p = a0; p < a1; ++p) {
    while (b.cell[p] >= (cy + 1) * nx) ++cy;
    // The row below, when it is not the top row seen through the boundary, holds only
    // particles before p (q < p): nothing to scan there.
    for (int drow = cy > 0 ? 0 : -1; drow <= 1; ++drow) {
      int row = cy + drow;
      double shift = 0;  // which image of the row: its x positions appear displaced by shift δ
      if (row < 0) row += ny, shift = -1;
      if (row >= ny) row -= ny, shift = 1;
      // Columns whose image (x + shift δ) can lie within `range` of x_a: column c of the
      // unwrapped grid is column col of image sx. The cells of a row up to where the columns
      // wrap hold consecutive particles (sorted by cell), so each image is one run of
      // candidates, in the order a cell-by-cell visit takes them.
      const double xc = s.x(p) - shift * s.offset;
      const int c0 = static_cast<int>(std::floor((xc - b.range) / b.w));
      const int c1 = static_cast<int>(std::floor((xc + b.range) / b.w));
      int col = c0, wraps = 0;  // c0 = col + wraps nx, col in [0, nx)
      while (col < 0) col += nx, --wraps;
      while (col >= nx) col -= nx, ++wraps;
      double sx = wraps;
      for (int c = c0; c <= c1;) {
        const int cells = std::min(c1 - c + 1, nx - col);
        const int first = row * nx + col;
        scan(p, std::max(b.cell_start[first], p + 1), b.cell_start[first + cells], shift, sx);
        c += cells, col += cells;
        if (col == nx) col = 0, sx += 1;
      }
    }
  }
  interior.finish(), image.finish();
}

/// Phase 7 (one thread): where each part goes in the list (interior pairs of every part,
/// then the image pairs: the same list for any number of chunks), and the list's size.
void place_parts(State& s, BuildScratch& b) {
  NeighbourList& list = s.list;
  std::size_t at = 0;
  for (auto& part : b.parts) part.at = at, at += part.i.size();
  list.interior = at;
  for (auto& part : b.parts) part.bat = at, at += part.bi.size();
  // Capacity left from a longer list (e.g. of the preparation) is memory the run never uses.
  // A list that outgrows its capacity gets 1/16 more: the length moves by a few pairs from
  // build to build, and an exact reserve reallocated and copied the list (~1 MB at N = 20000,
  // on one thread while the team waited: ~160 µs) at about every second build.
  auto fit = [at](auto& v) {
    if (v.capacity() > at + at / 4) v = {};
    if (v.capacity() < at) v.reserve(at + at / 16);
    v.resize(at);
  };
  fit(list.xy_byte_i), fit(list.xy_byte_j), fit(list.image), fit(list.range2), fit(list.in_contact);
}

/// Phase 8 (part c, any thread): its pairs copied into place with their σ_ij² and the
/// contact flags carried over from the old list.
void copy_part(State& s, const BuildScratch& b, const BuildScratch::Part& part) {
  NeighbourList& list = s.list;
  auto put = [&](std::size_t k, std::int32_t i, std::int32_t j, std::uint8_t code) {
    list.xy_byte_i[k] = NeighbourList::xy_byte(i), list.xy_byte_j[k] = NeighbourList::xy_byte(j);
    list.image[k] = code;
    list.range2[k] = range2_of(s, i, j);
    list.in_contact[k] = was_touching(b, i, j) ? list.contact_stamp : 0;
  };
  for (std::size_t k = 0; k < part.i.size(); ++k) put(part.at + k, part.i[k], part.j[k], own_image);
  for (std::size_t k = 0; k < part.bi.size(); ++k) put(part.bat + k, part.bi[k], part.bj[k], part.bcode[k]);
}

/// Phase 9 (one thread): the drift accumulators reset.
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

void build_neighbour_list_in_team(State& s, BuildScratch& b, const TeamMember& team, int chunks) {
  // Every phase that touches each particle or pair once is cut into `chunks` pieces; only the
  // old contacts' rows, the counting sort and the placing of the parts are serial.
  team.single([&] { prepare_build(s, b, chunks); });
  auto lo = [&](int c) { return static_cast<int>(static_cast<long long>(s.N) * c / chunks); };
  team.each(chunks, [&](int c) {
    collect_old_contacts(s, b, c, chunks, lo(c), lo(c + 1));
    box_and_cell(s, b, lo(c), lo(c + 1));
  });
  team.barrier();
  if (b.use_cells) {
    team.single([&] {
      sort_by_cell(s, b);
      for (auto& v : b.sorted) v.resize(s.N);
      b.sorted_xy.resize(2 * static_cast<std::size_t>(s.N));
      b.sorted_id.resize(s.N), b.sorted_cell.resize(s.N);
    });
    team.each(chunks, [&](int c) { gather_sorted(s, b, lo(c), lo(c + 1)); });
    team.barrier();
    team.single([&] { swap_sorted(s, b); });
  }
  team.single([&] { index_old_contacts(s, b); });
  team.each(chunks, [&](int c) { scan_pairs(s, b, lo(c), lo(c + 1), b.parts[c]); });
  team.barrier();
  team.single([&] { place_parts(s, b); });
  team.each(chunks, [&](int c) { copy_part(s, b, b.parts[c]); });
  team.barrier();
  team.single([&] { finish_build(s); });
}

std::size_t BuildScratch::heap_bytes() const {
  auto bytes = [](const auto& v) { return jamflow::sim::heap_bytes(v); };
  std::size_t n = bytes(cell) + bytes(cell_start) + bytes(sorted_cell) + bytes(order) + bytes(sorted_id) +
                  bytes(sorted_xy) + bytes(contact_start) +
                  bytes(contact_partner) + bytes(parts);
  for (const auto& v : sorted) n += bytes(v);
  for (const Part& p : parts)
    n += bytes(p.i) + bytes(p.j) + bytes(p.bi) + bytes(p.bj) + bytes(p.bcode) + bytes(p.touching_i) + bytes(p.touching_j);
  return n;
}

BuildScratch& kept_build_scratch() {
  static thread_local BuildScratch scratch;
  return scratch;
}

std::size_t kept_build_scratch_bytes() { return kept_build_scratch().heap_bytes(); }

void build_neighbour_list(State& s) { build_neighbour_list_in_team(s, kept_build_scratch(), TeamMember{}, 1); }

std::vector<std::pair<int, int>> brute_force_pairs(const State& s, double extra) {
  std::vector<std::pair<int, int>> out;
  // Every image: j + (a, b) boxes, with the row shift b carrying the offset b δ.
  for (int a = 0; a < s.N; ++a)
    for (int b = a + 1; b < s.N; ++b) {
      const double cut = 0.5 * (s.diameter[a] + s.diameter[b]) + extra;
      bool found = false;
      for (int sy = -1; sy <= 1 && !found; ++sy)
        for (int sx = -2; sx <= 2 && !found; ++sx) {
          const double dx = s.x(a) - (s.x(b) + sy * s.offset + sx * s.L);
          const double dy = s.y(a) - (s.y(b) + sy * s.L);
          found = dx * dx + dy * dy < cut * cut;
        }
      if (found) out.emplace_back(a, b);
    }
  return out;
}

}  // namespace jamflow::sim
