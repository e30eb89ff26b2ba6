// The per-particle arrays start on different cache sets (sim/particle_array.hpp): the kick and
// drift streams eight of them in lockstep, and arrays from mmap all start 16 bytes into a page.

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "random_state.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/particle_array.hpp"

namespace {

using jamflow::sim::ArrayColour;
using jamflow::sim::ParticleArray;
using jamflow::sim::State;

/// Offsets within a page of the eight arrays the kick and drift stream together.
std::vector<std::uintptr_t> page_offsets(const State& s) {
  std::vector<std::uintptr_t> o;
  for (const ParticleArray* v : {&s.vx, &s.vy, &s.fx, &s.fy, &s.diameter, &s.ux, &s.uy, &s.xy})
    o.push_back(reinterpret_cast<std::uintptr_t>(v->data()) % 4096);
  return o;
}

/// Every two arrays at least 512 bytes apart modulo a page (8 colours × 512 = 4096), and each
/// 64-byte aligned (a cache line, and what the simd loops may assume of an AVX load).
void expect_staggered(const State& s) {
  const std::vector<std::uintptr_t> o = page_offsets(s);
  for (std::size_t a = 0; a < o.size(); ++a) {
    EXPECT_EQ(o[a] % 64, 0u) << "array " << a;
    for (std::size_t b = a + 1; b < o.size(); ++b) {
      const std::uintptr_t d = (o[a] + 4096 - o[b]) % 4096;
      EXPECT_GE(std::min(d, 4096 - d), 512u) << "arrays " << a << " and " << b;
    }
  }
}

TEST(ParticleArrays, StartOnDifferentCacheSetsAfterBuildsAndCopies) {
  // 8 kB arrays: on the heap 8N + 16 bytes apart, which is 16 modulo a page for N = 1024.
  expect_staggered(jamflow::sim::testing::random_state(1024, 0.80, 5));
  State s = jamflow::sim::testing::random_state(20000, 0.80, 5);  // 160 kB arrays: from mmap
  expect_staggered(s);
  jamflow::sim::build_neighbour_list(s);  // swaps vx … diameter and xy with the scratch's
  expect_staggered(s);
  jamflow::sim::build_neighbour_list(s);  // and back
  expect_staggered(s);
  const State copy = s;
  expect_staggered(copy);
  State assigned;
  assigned = s;
  expect_staggered(assigned);
}

TEST(ParticleArrays, AnyArrayFreesAnyOtherAndKeepsItsValues) {
  // Large (staggered) and small (plain heap) buffers moved, swapped and grown across colours;
  // a buffer freed by the wrong rule would crash or be reported by the sanitizer build.
  for (std::size_t n : {std::size_t{100}, std::size_t{20000}}) {  // 800 B (plain heap) and 160 kB
    ParticleArray a = jamflow::sim::particle_array(ArrayColour::vx);
    ParticleArray b = jamflow::sim::particle_array(ArrayColour::uy);
    for (std::size_t k = 0; k < n; ++k) a.push_back(static_cast<double>(k)), b.push_back(-static_cast<double>(k));
    a.swap(b);
    EXPECT_EQ(a[n - 1], -static_cast<double>(n - 1));
    EXPECT_EQ(b[n - 1], static_cast<double>(n - 1));
    a = b;  // copy across colours
    EXPECT_EQ(a[n / 2], static_cast<double>(n / 2));
    b = std::move(a);
    b.resize(n + 10000, 1.5);  // reallocation: for n = 100 from a small buffer into a large one
    EXPECT_EQ(jamflow::sim::heap_bytes(b),
              b.capacity() * sizeof(double) + 64 + 512 * static_cast<std::size_t>(ArrayColour::uy));
    EXPECT_EQ(b[n - 1], static_cast<double>(n - 1));
    EXPECT_EQ(b[n + 9999], 1.5);
    b.shrink_to_fit();
    b.clear();
    b.shrink_to_fit();
  }
}

}  // namespace
