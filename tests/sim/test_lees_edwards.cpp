// Lees–Edwards images and crossings (DESIGN.md §1) and the neighbour list against brute force
// over all images, at offset zero and at arbitrary offsets, and under sustained shear.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "random_state.hpp"
#include "sim/integrator.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/pair_forces.hpp"
#include "sim/preparation.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::random_state;

namespace {

std::set<std::pair<int, int>> by_id(const State& s, const std::vector<std::pair<int, int>>& pairs) {
  std::set<std::pair<int, int>> out;
  for (auto [a, b] : pairs) out.insert(std::minmax(s.id[a], s.id[b]));
  return out;
}

std::vector<std::pair<int, int>> list_pairs(const State& s) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t k = 0; k < s.list.size(); ++k) out.emplace_back(s.list.i(k), s.list.j(k));
  return out;
}

}  // namespace

TEST(LeesEdwards, ImageAboveIsDisplacedByTheOffset) {
  // L = 10, δ = 2.5: j near the bottom at x = 1 has its image above at (1 + 2.5, y_j + 10).
  const PairVector r = nearest_image(3.4, 4.8, 1.0, -4.9, 10, 0.1, 2.5);
  EXPECT_DOUBLE_EQ(r.shift, 1);
  EXPECT_NEAR(r.dx, 3.4 - 3.5, 1e-14);
  EXPECT_NEAR(r.dy, 4.8 - 5.1, 1e-14);
  // Seen from the bottom particle, the partner is the image below (shift −1, x − δ).
  const PairVector q = nearest_image(1.0, -4.9, 3.4, 4.8, 10, 0.1, 2.5);
  EXPECT_DOUBLE_EQ(q.shift, -1);
  EXPECT_NEAR(q.dx, 0.1, 1e-14);
  EXPECT_NEAR(q.dy, 0.3, 1e-14);
  // The x periodicity applies after the offset: δ = 9.9 puts the image at x_j + 9.9 − 10.
  const PairVector w = nearest_image(0.5, 4.8, 0.4, -4.9, 10, 0.1, 9.9);
  EXPECT_NEAR(w.dx, 0.5 - (0.4 + 9.9 - 10), 1e-12);
}

TEST(LeesEdwards, CrossingTheTopReentersAtTheBottomShiftedAndSlowed) {
  State s;
  s.resize(1);
  s.L = 10;
  s.offset = 2.5;
  s.gamma_dot = 0.01;
  s.set_positions({1.0}, {5.02});
  s.vx = {0.3};
  wrap_into_box(s, 0);
  EXPECT_NEAR(s.y(0), -4.98, 1e-14);
  EXPECT_NEAR(s.x(0), 1.0 - 2.5 + 10, 1e-14);  // x − δ, back into [0, L)
  EXPECT_NEAR(s.vx[0], 0.3 - 0.01 * 10, 1e-15);  // v_x − γ̇L
  // And the reverse through the bottom.
  s.y(0) = -5.01;
  wrap_into_box(s, 0);
  EXPECT_NEAR(s.y(0), 4.99, 1e-14);
  EXPECT_NEAR(s.x(0), 1.0, 1e-12);
  EXPECT_NEAR(s.vx[0], 0.3, 1e-15);
}

TEST(LeesEdwards, OffsetStaysInTheBoxAndAdvancesByShearTimesL) {
  EXPECT_NEAR(advance_offset(9.99, 0.01, 10, 0.2), 0.01, 1e-12);
  EXPECT_NEAR(advance_offset(1.0, 0.01, 10, 0.2), 1.02, 1e-15);
}

TEST(NeighbourList, AtOffsetZeroEqualsThePlainPeriodicPairSet) {
  State s = random_state(600, 0.6, 7);
  build_neighbour_list(s);
  std::set<std::pair<int, int>> plain;
  for (int a = 0; a < s.N; ++a)
    for (int b = a + 1; b < s.N; ++b) {
      double dx = s.x(a) - s.x(b), dy = s.y(a) - s.y(b);
      dx -= s.L * std::round(dx / s.L);
      dy -= s.L * std::round(dy / s.L);
      const double cut = 0.5 * (s.diameter[a] + s.diameter[b]) + s.list.skin;
      if (dx * dx + dy * dy < cut * cut) plain.insert(std::minmax(s.id[a], s.id[b]));
    }
  EXPECT_EQ(by_id(s, list_pairs(s)), plain);
  EXPECT_GT(plain.size(), 600u);
}

TEST(NeighbourList, EqualsBruteForceOverAllImagesAtRandomOffsets) {
  for (int trial = 0; trial < 12; ++trial) {
    State s = random_state(500, 0.7, 100 + trial);
    s.offset = s.L * (trial / 12.0 + 0.0137 * trial);
    s.offset -= s.L * std::floor(s.offset / s.L);
    build_neighbour_list(s);
    EXPECT_EQ(by_id(s, list_pairs(s)), by_id(s, brute_force_pairs(s, s.list.skin))) << "offset " << s.offset;
  }
}

TEST(NeighbourList, SmallBoxFallsBackToAllPairsAndStaysExact) {
  State s = random_state(20, 0.5, 3);
  s.offset = 1.234;
  build_neighbour_list(s);
  EXPECT_EQ(by_id(s, list_pairs(s)), by_id(s, brute_force_pairs(s, s.list.skin)));
}

TEST(NeighbourList, RebuildCarriesTheContactsOverSoNoneIsCountedNew) {
  // A build re-sorts the particles and makes a new list: the pairs touching before must be
  // flagged touching in it (found through the new order), or every contact would count as a
  // new collision at every rebuild. Dense (many contacts), with cells (N = 500) and without
  // (N = 20, all pairs), at an offset where image pairs touch too.
  for (const int N : {500, 20}) {
    State s = random_state(N, 0.85, 7);
    s.offset = 0.37 * s.L;
    build_neighbour_list(s);
    const SpringDashpot law{0.05};
    const PairSums first = compute_pair_forces(s, law, true, true);
    ASSERT_GT(first.contacts, N / 4) << N;  // a test with few contacts would prove little
    EXPECT_EQ(first.new_contacts, first.contacts);
    for (int k = 0; k < s.N; ++k) s.x(k) += 0.1 * s.L;  // positions to wrap: a real re-sort
    build_neighbour_list(s);
    const PairSums again = compute_pair_forces(s, law, true, true);
    EXPECT_EQ(again.contacts, first.contacts) << N;
    EXPECT_EQ(again.new_contacts, 0) << N;
    // Against brute force: the flags mark exactly the touching pairs of the new list.
    long long flagged = 0;
    for (std::size_t k = 0; k < s.list.size(); ++k) flagged += s.list.touching(k);
    EXPECT_EQ(flagged, static_cast<long long>(brute_force_pairs(s, 0.0).size())) << N;
  }
}

// The integrator keeps one BuildScratch from build to build (no allocation per build): what a
// build leaves in it must not leak into the next — another state, another size, a team of two.
TEST(NeighbourList, AScratchKeptFromBuildToBuildGivesAFreshScratchsList) {
  const SpringDashpot law{0.05};
  auto touched = [&](State s) {  // contacts flagged, particles moved: the next build re-sorts and carries them
    build_neighbour_list(s);
    compute_pair_forces(s, law, false, true);
    for (int k = 0; k < s.N; ++k) s.x(k) += 0.1 * s.L;
    return s;
  };
  const State a = touched(random_state(500, 0.85, 7)), b = touched(random_state(300, 0.8, 8));
  BuildScratch kept;
  for (const State* next : {&a, &b, &a}) {
    for (const int team : {1, 2}) {
      State fresh = *next, reused = *next;
      BuildScratch own;
      build_neighbour_list_in_team(fresh, own, TeamMember{}, 1);
      run_in_team(team, [&](const TeamMember& member) { build_neighbour_list_in_team(reused, kept, member, team); });
      EXPECT_EQ(fresh.list.xy_byte_i, reused.list.xy_byte_i) << next->N << ' ' << team;
      EXPECT_EQ(fresh.list.xy_byte_j, reused.list.xy_byte_j);
      EXPECT_EQ(fresh.list.image, reused.list.image);
      EXPECT_EQ(fresh.list.contact_flags(), reused.list.contact_flags());
      EXPECT_EQ(fresh.id, reused.id);
      EXPECT_EQ(fresh.xy, reused.xy);
      EXPECT_EQ(fresh.vx, reused.vx);
    }
  }
  EXPECT_GT(std::count(a.list.in_contact.begin(), a.list.in_contact.end(), a.list.contact_stamp), 100);
}

TEST(NeighbourList, StaysValidUnderShearAndRebuildsRarely) {
  // At every 5th step the contacts the list sees are exactly the brute-force contacts, under
  // strong shear (Δγ = 2e-3 per step) and at a paper-like rate (2e-4 per step). The
  // affine-aware criterion lets the list live longer than the naive one (largest
  // displacement incl. the mean flow ≥ skin/2), which at y = L/2 moves γ̇ (L/2) Δt per step;
  // what is left is the non-affine motion (measured: 1.8× the naive life at γ̇ = 1e-2 and
  // 1.4× at 1e-3 in this 14σ box; the gain grows with L).
  for (const double gamma_dot : {1e-2, 1e-3}) {
    const Parameters p = parameters_from_json({{"N", 400}, {"phi", 0.75}});
    long long prep = 0;
    State s = prepare_state(p, derive(p), 1e-6, prep);  // relaxed, cool, with its γ̇ profile
    impose_shear_profile(s, gamma_dot - s.gamma_dot);
    s.gamma_dot = gamma_dot;
    const SpringDashpot law{0.05};
    initial_forces(s, law, false);
    const long long builds0 = s.list.builds;
    const int steps = 1500;
    for (int step = 0; step < steps; ++step) {
      const PairSums sums = velocity_verlet_step(s, law, 0.2, true, false);
      if (step % 5 == 0) {
        ASSERT_EQ(sums.contacts, static_cast<long long>(brute_force_pairs(s, 0.0).size())) << step;
      }
    }
    const double steps_per_build = static_cast<double>(steps) / static_cast<double>(s.list.builds - builds0);
    const double naive = 0.5 * s.list.skin / (gamma_dot * 0.5 * s.L * 0.2);
    EXPECT_GT(steps_per_build, 1.25 * naive) << "gamma_dot " << gamma_dot << ": naive " << naive;
  }
}

TEST(LeesEdwards, ContactAcrossTheTopAtLargeOffsetUsesTheImageTwoBoxesAway) {
  // L = 10, δ = 9.9: j near the bottom right at x = 9.85 has its image above at
  // x = 9.85 + 9.9 − 20 = −0.25, i.e. next to i at x = 0.05: x_i − x_j − δ = −19.7 needs
  // s_x = −2. A 3×3 image code aliased this pair to the image on the right (same row) and
  // the contact was lost, so the disks ran into each other (overlap failures in long runs).
  State s;
  s.resize(2);
  s.L = 10;
  s.offset = 9.9;
  s.gamma_dot = 0;
  s.set_positions({0.05, 9.85}, {4.8, -4.8});
  s.diameter = {1.0, 1.0};
  build_neighbour_list(s);
  ASSERT_EQ(s.list.size(), 1u);
  const PairSums sums = compute_pair_forces(s, SpringDashpot{0.0}, true, false);
  EXPECT_EQ(sums.contacts, 1);
  // r_ij = (0.3, −0.4), r = 0.5, overlap 0.5: f = k δ = 0.5 along r̂ on i (current order).
  const int i = s.id[0] == 0 ? 0 : 1;
  EXPECT_NEAR(s.fx[i], 0.5 * 0.3 / 0.5, 1e-12);
  EXPECT_NEAR(s.fy[i], 0.5 * -0.4 / 0.5, 1e-12);
  EXPECT_NEAR(s.fx[1 - i], -s.fx[i], 1e-15);
}
