// StepEnd::kick_pending leaves a step's second half kick to the next step's first pass; the
// trajectory must be the one of steps that end with their velocities, bit for bit, at any
// thread count, however the two kinds of step are interleaved (rebuilds, wrapping contact
// stamps and an offset that wraps included).

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "sim/engine.hpp"
#include "sim/failure_check.hpp"
#include "sim/integrator.hpp"
#include "sim/lees_edwards_box.hpp"
#include "sim/preparation.hpp"
#include "same_bits.hpp"
#include "sheared_state.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::same_bits;
using jamflow::sim::testing::strongly_sheared_state;

namespace {

void expect_same_state(const State& a, const State& b, int step) {
  EXPECT_TRUE(same_bits(a.xy, b.xy)) << step;
  EXPECT_TRUE(same_bits(a.vx, b.vx)) << step;
  EXPECT_TRUE(same_bits(a.vy, b.vy)) << step;
  EXPECT_TRUE(same_bits(a.fx, b.fx)) << step;
  EXPECT_TRUE(same_bits(a.fy, b.fy)) << step;
  EXPECT_EQ(a.offset, b.offset) << step;
  EXPECT_EQ(a.list.builds, b.list.builds) << step;
  EXPECT_EQ(a.list.contact_stamp, b.list.contact_stamp) << step;
}

}  // namespace

TEST(KickPending, SameBitsAsStepsEndingWithVelocities) {
  const SpringDashpot law{0.3};
  const State start = strongly_sheared_state(law);  // rebuilds and, in 700 steps, a wrap of the offset
  for (const int threads : {1, 2, 3}) {
    State a = start, b = start;
    a.threads = b.threads = threads;
    const long long builds0 = a.list.builds;
    for (int step = 1; step <= 700; ++step) {
      const bool virial = step % 10 == 0;
      // Runs of pending steps of varying length, a thread-count change, and complete_kick
      // taken between steps (as a checkpoint does).
      const bool pending = step % 7 != 0 && step % 11 != 3;
      if (step == 350) b.threads = threads == 1 ? 2 : 1, a.threads = b.threads;
      const PairSums sa = velocity_verlet_step(a, law, 0.2, virial, true);
      const PairSums sb =
          velocity_verlet_step(b, law, 0.2, virial, true, pending ? StepEnd::kick_pending : StepEnd::velocities);
      ASSERT_EQ(sa.new_contacts, sb.new_contacts) << step;
      ASSERT_EQ(sa.virial_trace, sb.virial_trace) << step;
      ASSERT_EQ(sa.worst_overlap, sb.worst_overlap) << step;
      if (step % 13 == 0) complete_kick(b);
      if (!b.kick_pending) expect_same_state(a, b, step);
    }
    complete_kick(b);
    expect_same_state(a, b, 700);
    EXPECT_GT(a.list.builds - builds0, 5) << "the test should cross rebuilds";
  }
}

// The end-of-step checks a step takes on its team (EndChecks): the peculiar sums must be the
// bits of the sampler's single loop over all particles at any thread count (the chunks are
// handed on in order), and a NaN in any chunk must be seen — and found by first_non_finite.
TEST(EndChecks, PeculiarSumsAreTheSingleLoopsBitsAndNaNIsSeenInAnyChunk) {
  const Parameters p = parameters_from_json({{"N", 900}, {"phi", 0.82}});
  long long prep = 0;
  State start = prepare_state(p, derive(p), 1e-4, prep);
  const SpringDashpot law{0.3};
  initial_forces(start, law, false);
  for (const int threads : {1, 2, 3, 4}) {
    State s = start;
    s.threads = threads;
    for (int step = 1; step <= 40; ++step) {
      EndChecks checks;
      checks.kinetics = step % 2 == 0;
      velocity_verlet_step(s, law, 0.2, true, false, StepEnd::velocities, &checks);
      EXPECT_FALSE(checks.non_finite) << threads << ' ' << step;
      PeculiarSums serial;
      add_peculiar_sums(s, 0, s.N, serial);
      if (checks.kinetics) {
        ASSERT_EQ(checks.peculiar.p2, serial.p2) << threads << ' ' << step;  // bit for bit, not near
        ASSERT_EQ(checks.peculiar.pxy, serial.pxy) << threads << ' ' << step;
        EXPECT_GT(serial.p2, 0);
      } else {
        EXPECT_EQ(checks.peculiar.p2, 0) << "not asked for";
      }
    }
    // A NaN velocity in the first, a middle and the last particle (every chunk's edge).
    for (const int k : {0, s.N / 2, s.N - 1}) {
      State bad = s;
      bad.vy[k] = std::numeric_limits<double>::quiet_NaN();
      const int planted = bad.id[k];  // (a rebuild in the step would renumber the particles)
      EndChecks checks;
      velocity_verlet_step(bad, law, 0.2, false, false, StepEnd::velocities, &checks);
      EXPECT_TRUE(checks.non_finite) << threads << ' ' << k;
      const auto failure = first_non_finite(bad, 41);
      ASSERT_TRUE(failure.has_value());
      EXPECT_EQ(failure->particle, planted) << "the first non-finite value is the one planted";
      EndChecks none;
      velocity_verlet_step(bad, law, 0.2, false, false, StepEnd::kick_pending, &none);
      EXPECT_FALSE(none.non_finite) << "a pending step reads no end velocities, so it checks nothing";
    }
  }
}
