// The threads' particle split (thread_split.hpp): equal stripes on segment boundaries, and the
// move towards equal time per thread from measured work.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "sim/thread_split.hpp"

using namespace jamflow::sim;

namespace {
using Split = std::vector<std::int32_t>;

bool on_segment_boundaries(const Split& split) {
  for (std::size_t t = 1; t + 1 < split.size(); ++t)
    if (split[t] % virial_segment != 0 || split[t] < split[t - 1]) return false;
  return split.back() >= split[split.size() - 2];
}
}  // namespace

TEST(ThreadSplit, EqualStripesOnSegmentBoundaries) {
  EXPECT_EQ(equal_split(20000, 2), (Split{0, 9984, 20000}));  // 10000 / 64 = 156.25 → 156 segments
  EXPECT_EQ(equal_split(2401, 2), (Split{0, 1216, 2401}));    // 18.76 → 19
  EXPECT_EQ(equal_split(2401, 3), (Split{0, 832, 1600, 2401}));    // 12.5 → 13, 25.0
  EXPECT_EQ(equal_split(5, 1), (Split{0, 5}));
  // Fewer segments than threads: some own nothing, none owns a partial segment but the last.
  const Split few = equal_split(100, 4);
  EXPECT_TRUE(on_segment_boundaries(few));
  EXPECT_EQ(few.front(), 0);
  EXPECT_EQ(few.back(), 100);
  // Enough segments: every thread gets at least one (the last one's is partial: 3000 = 46 × 64 + 56).
  const Split many = equal_split(3000, 40);
  for (std::size_t t = 0; t + 2 < many.size(); ++t) EXPECT_GE(many[t + 1] - many[t], 64) << t;
  EXPECT_EQ(many[40] - many[39], 56);
  EXPECT_TRUE(on_segment_boundaries(many));
}

// Thread 0 took twice as long for as many particles: it is half as fast, so equal time gives it
// a third of them (cut at 682.7); the first move goes halfway, from 1024 to 853.3 → 832 (13
// segments); repeated with the times the new split would take, it settles within a segment.
TEST(ThreadSplit, MovesHalfwayTowardsEqualTime) {
  Split split{0, 1024, 2048};
  split = balanced_split(split, {2.0, 1.0});
  EXPECT_EQ(split, (Split{0, 832, 2048}));
  for (int round = 0; round < 8; ++round) {
    const double slow = 2.0 * split[1], fast = 1.0 * (split[2] - split[1]);  // time ∝ particles / speed
    split = balanced_split(split, {slow, fast});
  }
  EXPECT_NEAR(split[1], 2048.0 / 3, virial_segment);
  EXPECT_TRUE(on_segment_boundaries(split));
}

TEST(ThreadSplit, EqualTimesKeepTheSplit) {
  const Split split{0, 640, 1600, 2401};
  EXPECT_EQ(balanced_split(split, {1.0, 1.0, 1.0}), split);
  // Equal speeds on unequal stripes are unequal times: towards equal stripes (halfway: 720 → 704).
  EXPECT_EQ(balanced_split(split, {640.0, 960.0, 801.0}), (Split{0, 704, 1600, 2401}));
}

TEST(ThreadSplit, NothingToGoByKeepsTheSplit) {
  const Split split{0, 1024, 2048};
  EXPECT_EQ(balanced_split(split, {0.0, 1.0}), split);   // a thread with work and no time measured
  EXPECT_EQ(balanced_split(split, {1.0}), split);        // times of another thread count
  EXPECT_EQ(balanced_split(Split{0, 2048}, {5.0}), (Split{0, 2048}));
}

// A thread that owns nothing is given the others' mean speed, so it gets work back.
TEST(ThreadSplit, AThreadWithNothingGetsWorkBack) {
  const Split split = balanced_split(Split{0, 0, 2048}, {0.0, 1.0});
  EXPECT_EQ(split, (Split{0, 512, 2048}));  // halfway from 0 to 1024
}

namespace {
/// `steps` steps of `ticks` each, then a build.
void interval(SplitBalancer& b, Split& split, double ticks, const std::vector<double>& busy, int steps = 20) {
  for (int k = 0; k < steps; ++k) b.step_taken(static_cast<std::uint64_t>(ticks));
  b.at_build(split, busy);
}
}  // namespace

// The proposal is tried for one interval and kept when the team's median step got ≥ 1 % shorter.
TEST(SplitBalancer, KeepsAProposalThatShortensTheStep) {
  SplitBalancer b;
  Split split{0, 1024, 2048};
  interval(b, split, 1000, {2.0, 1.0});
  ASSERT_EQ(split, (Split{0, 832, 2048})) << "balanced_split's proposal, on trial";
  interval(b, split, 900, {1.6, 1.2});  // 10 % shorter: kept, and the next proposal goes on from it
  EXPECT_EQ(split[1], balanced_split(Split{0, 832, 2048}, {1.6, 1.2})[1]);
  EXPECT_NE(split[1], 1024);
}

// A proposal that did not shorten the step goes back, and proposals pause 1, 2, 4 … builds.
TEST(SplitBalancer, RevertsAProposalThatDidNotHelpAndPausesLonger) {
  SplitBalancer b;
  const Split start{0, 1024, 2048};
  Split split = start;
  const std::vector<double> uneven{2.0, 1.0};
  interval(b, split, 1000, uneven);
  ASSERT_NE(split, start);
  interval(b, split, 995, uneven);  // 0.5 % shorter: noise, not kept
  EXPECT_EQ(split, start);
  interval(b, split, 1000, uneven);  // paused for one build
  EXPECT_EQ(split, start);
  interval(b, split, 1000, uneven);  // tried again
  EXPECT_NE(split, start);
  interval(b, split, 1100, uneven);  // worse: back, now paused for two
  EXPECT_EQ(split, start);
  for (int k = 0; k < 2; ++k) {
    interval(b, split, 1000, uneven);
    EXPECT_EQ(split, start) << k;
  }
  interval(b, split, 1000, uneven);
  EXPECT_NE(split, start);
}

// Too few steps since the last build: nothing measured yet, the split is left alone.
TEST(SplitBalancer, WaitsForSixteenSteps) {
  SplitBalancer b;
  Split split{0, 1024, 2048};
  interval(b, split, 1000, {2.0, 1.0}, SplitBalancer::min_steps - 1);
  EXPECT_EQ(split, (Split{0, 1024, 2048}));
  interval(b, split, 1000, {2.0, 1.0}, 1);  // now 16
  EXPECT_EQ(split, (Split{0, 832, 2048}));
}
