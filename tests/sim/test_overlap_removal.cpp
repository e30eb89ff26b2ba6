// Overlap removal of the preparation (FIRE, sim/overlap_removal.hpp): below jamming the
// overlaps vanish, and fast; above it the state is an energy minimum (forces balanced); the
// list stays valid while the disks move; the result is a function of the start only.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "random_state.hpp"
#include "sim/contact_law.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/overlap_removal.hpp"
#include "sim/pair_forces.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::random_state;

namespace {

State relaxed_start(int N, double phi, unsigned long seed) {
  State s = random_state(N, phi, seed);
  build_neighbour_list(s);
  return s;
}

struct Overlap {
  double depth, sigma;  ///< σ_ij − r_ij and σ_ij
};

/// Every overlapping pair, by brute force over all images (independent of the list).
std::vector<Overlap> overlaps(const State& s) {
  std::vector<Overlap> out;
  for (auto [i, j] : brute_force_pairs(s, 0.0)) {
    const PairVector r = nearest_image(s.x(i), s.y(i), s.x(j), s.y(j), s.L, 1 / s.L, s.offset);
    const double sigma = 0.5 * (s.diameter[i] + s.diameter[j]);
    out.push_back({sigma - std::hypot(r.dx, r.dy), sigma});
  }
  return out;
}

/// Largest overlap (σ_ij − r_ij)/σ_ij over every pair.
double worst_overlap(const State& s) {
  double worst = 0;
  for (const Overlap& o : overlaps(s)) worst = std::max(worst, o.depth / o.sigma);
  return worst;
}

/// Two disks of diameter 1 in a box of side 10 at (x0, y) and (x1, y), with their list.
State two_disks(double x0, double x1, double y) {
  State s;
  s.resize(2);
  s.L = 10;
  s.diameter = {1.0, 1.0};
  s.set_positions({x0, x1}, {y, y});
  build_neighbour_list(s);
  return s;
}

}  // namespace

TEST(OverlapRemoval, BelowJammingTheOverlapsVanishInAFewHundredForceEvaluations) {
  // φ = 0.80 < φ_J ≈ 0.85: the random placement's overlaps (up to a diameter) can all vanish.
  // FIRE gets there in 300–400 evaluations at N = 2401 and 20000; the gradient descent it
  // replaced (α = 0.1) needed 10 000–17 000, so a bound of 1500 fails if FIRE's inertia is lost.
  State s = relaxed_start(1024, 0.80, 3);
  ASSERT_GT(worst_overlap(s), 0.5);  // the start really overlaps
  const OverlapRemoval r = remove_overlaps(s);
  EXPECT_TRUE(r.converged());
  EXPECT_LT(r.energy_per_particle, energy_per_particle_goal);
  EXPECT_LE(r.iterations, 1500);
  // Energy per particle 1e-10 bounds every overlap by sqrt(2 N 1e-10) ≈ 4.5e-4 σ (one pair
  // holding all of it); brute force, independent of the list the energy was summed over.
  EXPECT_LT(worst_overlap(s), 1e-3);
  for (int k = 0; k < s.N; ++k) ASSERT_TRUE(s.vx[k] == 0 && s.vy[k] == 0);
}

TEST(OverlapRemoval, AboveJammingItEndsAtAnEnergyMinimum) {
  // φ = 0.90 > φ_J: overlaps remain, and the state FIRE leaves is (close to) mechanical
  // equilibrium: the net force on a disk is small against the contact forces it sums.
  State s = relaxed_start(512, 0.90, 5);
  const OverlapRemoval r = remove_overlaps(s);
  EXPECT_FALSE(r.converged());
  EXPECT_LT(r.iterations, overlap_removal_cap);  // it stops on its own (no progress), not at the cap
  EXPECT_GT(r.energy_per_particle, 1e-6);
  compute_pair_forces(s, SpringDashpot{0.0}, false, false);
  double net2 = 0, contact = 0;
  for (int k = 0; k < s.N; ++k) net2 += s.fx[k] * s.fx[k] + s.fy[k] * s.fy[k];
  const std::vector<Overlap> touching = overlaps(s);
  for (const Overlap& o : touching) contact += o.depth;  // k = 1: the force is the overlap
  const long long contacts = static_cast<long long>(touching.size());
  ASSERT_GT(contacts, s.N);  // jammed: more than one contact per disk (isostatic: ~2)
  const double rms_net = std::sqrt(net2 / s.N), mean_contact = contact / static_cast<double>(contacts);
  EXPECT_LT(rms_net, 0.01 * mean_contact) << "rms net force " << rms_net << ", mean contact force " << mean_contact;
}

TEST(OverlapRemoval, TheListStaysCompleteWhileTheDisksMove) {
  // Every overlapping pair found by brute force over all images is in the list at the end
  // (the displacements are accounted for in the rebuild test), and no pair is listed twice.
  State s = relaxed_start(900, 0.95, 8);
  const OverlapRemoval r = remove_overlaps(s);
  EXPECT_GT(s.list.builds, 1);  // the disks moved by more than the skin allows
  std::set<std::pair<int, int>> listed;
  for (std::size_t k = 0; k < s.list.size(); ++k) listed.insert(std::minmax(s.list.i(k), s.list.j(k)));
  EXPECT_EQ(listed.size(), s.list.size());
  for (auto [i, j] : brute_force_pairs(s, 0.0)) EXPECT_TRUE(listed.count(std::minmax(i, j))) << i << " " << j;
  EXPECT_TRUE(std::isfinite(r.energy_per_particle));
  EXPECT_LT(worst_overlap(s), 0.3);  // the engine's failure bound
}

TEST(OverlapRemoval, IsAFunctionOfTheStartOnly) {
  State a = relaxed_start(700, 0.84, 11), b = relaxed_start(700, 0.84, 11);
  const OverlapRemoval ra = remove_overlaps(a), rb = remove_overlaps(b);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(a.xy, b.xy);
  EXPECT_EQ(a.id, b.id);
}

TEST(OverlapRemoval, TwoDisksArePushedApartAlongTheirLineAndNoFurther) {
  // Disks of diameter 1 at distance 0.5 (overlap half a diameter): equal and opposite forces,
  // so they separate along x about their fixed centre to a distance 1 (to the energy goal:
  // (1 − r)²/2 < 2 · 1e-10, so 1 − r < 2e-5); disks already apart cost no force evaluation.
  State s = two_disks(4.75, 5.25, 0.5);
  const OverlapRemoval r = remove_overlaps(s);
  EXPECT_TRUE(r.converged());
  const double cx = 0.5 * (s.x(0) + s.x(1)), r01 = std::abs(s.x(1) - s.x(0));
  EXPECT_NEAR(cx, 5.0, 1e-12);
  EXPECT_NEAR(s.y(0), 0.5, 1e-12);
  EXPECT_NEAR(s.y(1), 0.5, 1e-12);
  EXPECT_GT(r01, 1 - 2e-5);
  EXPECT_LT(r01, 1 + 0.05);  // not flung apart: FIRE's inertia is damped at the minimum
  EXPECT_GT(r.iterations, 0);

  State apart = two_disks(2.0, 6.0, 0.0);
  const OverlapRemoval none = remove_overlaps(apart);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.energy_per_particle, 0.0);
  EXPECT_EQ(apart.x(0) + apart.x(1), 8.0);
}
