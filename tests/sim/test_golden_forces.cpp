// Golden forces: the engine's list + pair loop against forces, virial and contact count of a
// fixed 24-disk configuration computed independently (tests/sim/golden/make_golden_forces.py:
// plain Python, every pair against all 15 Lees–Edwards images, no lists). Guards the fast
// pair loop (interleaved positions, σ² per pair, AVX build, image codes, one or two passes)
// against any drift; the two passes against the one on dense and sparse random disks.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "golden_forces.hpp"
#include "random_state.hpp"
#include "same_bits.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/pair_forces.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::same_bits;

namespace {

State golden_state(int threads) {
  State s;
  s.resize(golden::N);
  s.L = golden::L;
  s.offset = golden::offset;
  s.gamma_dot = golden::gamma_dot;
  s.list.skin = 0.2;
  s.threads = threads;
  for (int k = 0; k < golden::N; ++k) {
    s.diameter[k] = golden::diameter[k];
    s.x(k) = golden::x[k];
    s.y(k) = golden::y[k];
    s.vx[k] = golden::vx[k];
    s.vy[k] = golden::vy[k];
  }
  build_neighbour_list(s);  // re-sorts the particles: s.id maps back to the golden numbering
  return s;
}

void expect_golden(State& s, PairPass pass = PairPass::automatic) {
  const PairSums sums = compute_pair_forces(s, SpringDashpot{golden::zeta}, true, true, pass);
  EXPECT_EQ(sums.contacts, golden::contacts);
  EXPECT_EQ(sums.new_contacts, golden::contacts);  // nothing touched before
  EXPECT_NEAR(sums.virial_trace, golden::virial_trace, 1e-13);
  EXPECT_NEAR(sums.virial_xy, golden::virial_xy, 1e-13);
  for (int k = 0; k < s.N; ++k) {
    EXPECT_NEAR(s.fx[k], golden::fx[s.id[k]], 1e-13) << "particle " << s.id[k];
    EXPECT_NEAR(s.fy[k], golden::fy[s.id[k]], 1e-13) << "particle " << s.id[k];
  }
  // A second evaluation at the same state: every contact continues, none is new.
  EXPECT_EQ(compute_pair_forces(s, SpringDashpot{golden::zeta}, false, true, pass).new_contacts, 0);
}

struct Evaluation {
  PairSums sums;
  std::vector<double> fx, fy;
};

/// Forces, virial and contact counts of random disks at phi (offset and shear on, so image
/// pairs are shifted), the second of two tracked evaluations (new contacts counted against the first).
Evaluation random_disks(double phi, int threads, PairPass pass) {
  State s = jamflow::sim::testing::random_state(3000, phi, 11);
  s.offset = 0.37 * s.L;
  s.gamma_dot = 0.01;
  s.threads = threads;
  build_neighbour_list(s);
  compute_pair_forces(s, SpringDashpot{0.3}, false, true, pass);
  for (int k = 0; k < s.N; ++k) s.x(k) += 1e-3 * std::sin(k);  // some contacts end, some begin
  Evaluation e;
  e.sums = compute_pair_forces(s, SpringDashpot{0.3}, true, true, pass);
  e.fx.assign(s.fx.begin(), s.fx.end()), e.fy.assign(s.fy.begin(), s.fy.end());
  return e;
}

void expect_same_bits(const Evaluation& a, const Evaluation& b) {
  EXPECT_EQ(a.sums.contacts, b.sums.contacts);
  EXPECT_EQ(a.sums.new_contacts, b.sums.new_contacts);
  EXPECT_EQ(a.sums.worst_particle, b.sums.worst_particle);
  EXPECT_TRUE(same_bits(a.sums.virial_trace, b.sums.virial_trace));
  EXPECT_TRUE(same_bits(a.sums.virial_xy, b.sums.virial_xy));
  EXPECT_TRUE(same_bits(a.sums.worst_overlap, b.sums.worst_overlap));
  EXPECT_TRUE(same_bits(a.fx, b.fx));
  EXPECT_TRUE(same_bits(a.fy, b.fy));
}

}  // namespace

TEST(GoldenForces, OneThreadMatchesIndependentComputation) {
  State s = golden_state(1);
  expect_golden(s);
}

TEST(GoldenForces, TwoThreadsMatchIndependentComputation) {
  State s = golden_state(2);
  expect_golden(s);
}

TEST(GoldenForces, TwoPassesMatchIndependentComputation) {
  for (int threads : {1, 2}) {
    State s = golden_state(threads);
    expect_golden(s, PairPass::two);
    State t = golden_state(threads);
    expect_golden(t, PairPass::one);
  }
}

// Dense (φ = 0.84 random: most blocks have far more than 1/16 of their pairs in contact, so
// automatic takes two passes) and sparse (φ = 0.3: one pass), 1 and 2 threads: every way of
// walking the pairs gives the same bits.
TEST(PairPasses, EveryWayGivesTheSameBits) {
  for (double phi : {0.84, 0.3}) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE(::testing::Message() << "phi " << phi << ", threads " << threads);
      const Evaluation one = random_disks(phi, threads, PairPass::one);
      ASSERT_GT(one.sums.contacts, phi > 0.5 ? 2000 : 50);
      ASSERT_GT(one.sums.new_contacts, 0);
      expect_same_bits(one, random_disks(phi, threads, PairPass::two));
      expect_same_bits(one, random_disks(phi, threads, PairPass::automatic));
    }
  }
}
