// Golden forces: the engine's list + pair loop against forces, virial and contact count of a
// fixed 24-disk configuration computed independently (tests/sim/golden/make_golden_forces.py:
// plain Python, every pair against all 15 Lees–Edwards images, no lists). Guards the fast
// pair loop (interleaved positions, σ² per pair, AVX build, image codes) against any drift.

#include <gtest/gtest.h>

#include <cmath>

#include "golden_forces.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/pair_forces.hpp"

using namespace jamflow::sim;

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
    s.x[k] = golden::x[k];
    s.y[k] = golden::y[k];
    s.vx[k] = golden::vx[k];
    s.vy[k] = golden::vy[k];
  }
  build_neighbour_list(s);  // re-sorts the particles: s.id maps back to the golden numbering
  return s;
}

void expect_golden(State& s) {
  const PairSums sums = compute_pair_forces(s, SpringDashpot{golden::zeta}, true, true);
  EXPECT_EQ(sums.contacts, golden::contacts);
  EXPECT_EQ(sums.new_contacts, golden::contacts);  // nothing touched before
  EXPECT_NEAR(sums.virial_trace, golden::virial_trace, 1e-13);
  EXPECT_NEAR(sums.virial_xy, golden::virial_xy, 1e-13);
  for (int k = 0; k < s.N; ++k) {
    EXPECT_NEAR(s.fx[k], golden::fx[s.id[k]], 1e-13) << "particle " << s.id[k];
    EXPECT_NEAR(s.fy[k], golden::fy[s.id[k]], 1e-13) << "particle " << s.id[k];
  }
  // A second evaluation at the same state: every contact continues, none is new.
  EXPECT_EQ(compute_pair_forces(s, SpringDashpot{golden::zeta}, false, true).new_contacts, 0);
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
