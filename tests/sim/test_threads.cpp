// OpenMP inside one run (owner computes, pair_forces_owned): every thread sums the forces of
// its own particles in the serial loop's order, and the virial goes by 64-particle segments
// folded in order, so forces, virial and the whole trajectory are the one-thread bits at any
// thread count and any split of the particles between the threads (which follows their
// measured speed: thread_split.hpp).

#include <gtest/gtest.h>
#include <omp.h>

#include "random_state.hpp"
#include "same_bits.hpp"
#include "sheared_state.hpp"
#include "sim/engine.hpp"
#include "sim/integrator.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/pair_forces.hpp"

#include <cmath>
#include <vector>

using namespace jamflow::sim;
using jamflow::sim::testing::random_state;
using jamflow::sim::testing::same_bits;
using jamflow::sim::testing::strongly_sheared_state;

namespace {
nlohmann::json physics(nlohmann::json s) {
  s.erase("wall_s");
  s.erase("cpu_s");
  s.erase("particle_steps_per_s");
  s.erase("parameters");
  return s;
}
Parameters threaded(int threads) {
  return parameters_from_json({{"N", 600}, {"tau_c", 5e-3}, {"strain_equil", 0.3}, {"strain_sample", 1.0},
                               {"threads", threads}});
}
/// A threaded evaluation's forces, flags, counts and virial against the serial one's, bit for bit.
void expect_serial_bits(const State& serial, const State& threaded, const PairSums& a, const PairSums& b) {
  EXPECT_TRUE(same_bits(serial.fx, threaded.fx));
  EXPECT_TRUE(same_bits(serial.fy, threaded.fy));
  EXPECT_EQ(serial.list.contact_flags(), threaded.list.contact_flags());
  EXPECT_EQ(a.contacts, b.contacts) << "each pair counted once, by the thread of its i";
  EXPECT_EQ(a.new_contacts, b.new_contacts);
  EXPECT_EQ(a.worst_overlap, b.worst_overlap);
  EXPECT_TRUE(same_bits(a.virial_trace, b.virial_trace));
  EXPECT_TRUE(same_bits(a.virial_xy, b.virial_xy));
}
}  // namespace

// 40 threads on N = 3000 give stripes of 75 particles, less than the ~110 (a row of cells) a
// pair spans: there a thread's pairs reach the particles of the thread after next.
TEST(Threads, ForcesAreTheSerialBitsAtAnyThreadCount) {
  State one = random_state(3000, 0.8, 21);
  build_neighbour_list(one);
  const SpringDashpot law{0.1};
  State two_rounds = one;
  compute_pair_forces(two_rounds, law, true, true);  // a first tracked evaluation: stamps to carry
  for (const int threads : {2, 3, 40}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    State serial = two_rounds, threaded = two_rounds;
    serial.threads = 1;
    threaded.threads = threads;
    // Move the particles a little, so that some contacts are new at the second evaluation.
    for (State* s : {&serial, &threaded})
      for (int k = 0; k < s->N; ++k) s->x(k) += 0.02 * std::sin(k), s->y(k) += 0.02 * std::cos(3.0 * k);
    const PairSums a = compute_pair_forces(serial, law, true, true);
    const PairSums b = compute_pair_forces(threaded, law, true, true);
    if (threads == 40) {  // the case the comment above is about
      bool beyond_next = false;
      for (int u = 2; u < threads; ++u) beyond_next = beyond_next || threaded.list.incoming[u] < threaded.list.own[u - 1];
      EXPECT_TRUE(beyond_next) << "no pair reaches the thread after next: the case is not tested";
    }
    EXPECT_GT(a.contacts, 500);
    EXPECT_GT(a.new_contacts, 10);
    expect_serial_bits(serial, threaded, a, b);
  }
}

// Splits far from the equal one (segment boundaries; one thread with almost nothing, or
// nothing at all): the same forces, flags, counts and virial bits as one thread.
TEST(Threads, ForcesDoNotDependOnTheSplit) {
  State start = random_state(3000, 0.8, 22);
  build_neighbour_list(start);
  const SpringDashpot law{0.1};
  State serial = start;
  const PairSums a = compute_pair_forces(serial, law, true, true);
  ASSERT_GT(a.contacts, 500);
  const std::vector<std::vector<std::int32_t>> splits = {
      {0, 64, 3000}, {0, 2944, 3000}, {0, 0, 3000}, {0, 1536, 1600, 3000}, {0, 640, 640, 2560, 3000}};
  for (const auto& split : splits) {
    SCOPED_TRACE(::testing::Message() << split.size() - 1 << " threads, second cut " << split[1]);
    State threaded = start;
    threaded.threads = static_cast<int>(split.size()) - 1;
    threaded.list.split = split;
    const PairSums b = compute_pair_forces(threaded, law, true, true);
    ASSERT_EQ(threaded.list.split, split) << "the test's split was not the one used";
    expect_serial_bits(serial, threaded, a, b);
  }
}

// A split that does not cut on segment boundaries (two threads would share a segment's virial),
// or is not one of the state's N, is replaced by the equal one.
TEST(Threads, ASplitOffTheSegmentsIsReplaced) {
  State s = random_state(3000, 0.8, 23);
  build_neighbour_list(s);
  for (const std::vector<std::int32_t>& bad : std::vector<std::vector<std::int32_t>>{
           {0, 100, 3000}, {0, 1536, 2999}, {0, 1600, 1536, 3000}, {64, 1536, 3000}}) {
    State t = s;
    t.threads = static_cast<int>(bad.size()) - 1;
    t.list.split = bad;
    compute_pair_forces(t, SpringDashpot{0.1}, true, false);
    EXPECT_EQ(t.list.split, equal_split(3000, t.threads)) << bad[1];
  }
}

// Sheared steps with rebuilds (the team's build, then the threads' pair ranges found anew),
// sampling and pending kicks: positions, velocities and the virial stay the one-thread bits.
TEST(Threads, TrajectoryIsTheSerialOneAtAnyThreadCount) {
  const SpringDashpot law{0.3};
  const State start = strongly_sheared_state(law);
  State serial = start;
  serial.threads = 1;
  std::vector<State> threaded(3, start);
  for (int t = 0; t < 3; ++t) threaded[t].threads = t + 2;
  for (int step = 1; step <= 400; ++step) {
    const bool sample = step % 10 == 0;
    const StepEnd end = sample ? StepEnd::velocities : StepEnd::kick_pending;
    const PairSums a = velocity_verlet_step(serial, law, 0.2, sample, true, end);
    for (State& s : threaded) {
      const PairSums b = velocity_verlet_step(s, law, 0.2, sample, true, end);
      ASSERT_EQ(a.new_contacts, b.new_contacts) << s.threads << ' ' << step;
      ASSERT_EQ(a.contacts, b.contacts) << s.threads << ' ' << step;
      if (sample) {
        ASSERT_TRUE(same_bits(serial.xy, s.xy)) << s.threads << ' ' << step;
        ASSERT_TRUE(same_bits(serial.vx, s.vx)) << s.threads << ' ' << step;
        ASSERT_TRUE(same_bits(serial.vy, s.vy)) << s.threads << ' ' << step;
        ASSERT_TRUE(same_bits(a.virial_trace, b.virial_trace)) << s.threads << ' ' << step;
        ASSERT_TRUE(same_bits(a.virial_xy, b.virial_xy)) << s.threads << ' ' << step;
      }
    }
  }
  EXPECT_GT(serial.list.builds - start.list.builds, 5) << "the test should cross rebuilds";
  for (const State& s : threaded) EXPECT_EQ(s.list.builds, serial.list.builds);
}

// The split moved between steps and at builds (as rebalance does, but arbitrarily; the
// balancing itself off): still the one-thread trajectory and sums.
TEST(Threads, TrajectoryDoesNotDependOnSplitChanges) {
  const SpringDashpot law{0.3};
  const State start = strongly_sheared_state(law);
  State serial = start, threaded = start;
  serial.threads = 1;
  threaded.threads = 2;
  threaded.balance_threads = false;
  const int segments = static_cast<int>(virial_segments(start.N));
  long long moved = 0;
  for (int step = 1; step <= 300; ++step) {
    const bool sample = step % 5 == 0;
    const StepEnd end = sample ? StepEnd::velocities : StepEnd::kick_pending;
    if (step % 7 == 0) {  // a new cut, taken up at once (the pair ranges found anew)
      threaded.list.split = {0, std::min(threaded.N, (step * 13 % segments) * virial_segment), threaded.N};
      threaded.list.ranges_build = -1;
      ++moved;
    }
    const PairSums a = velocity_verlet_step(serial, law, 0.2, sample, true, end);
    const PairSums b = velocity_verlet_step(threaded, law, 0.2, sample, true, end);
    ASSERT_EQ(a.contacts, b.contacts) << step;
    if (sample) {
      ASSERT_TRUE(same_bits(serial.xy, threaded.xy)) << step;
      ASSERT_TRUE(same_bits(serial.vx, threaded.vx)) << step;
      ASSERT_TRUE(same_bits(a.virial_trace, b.virial_trace)) << step;
      ASSERT_TRUE(same_bits(a.virial_xy, b.virial_xy)) << step;
    }
  }
  EXPECT_GT(moved, 40);
  EXPECT_GT(serial.list.builds - start.list.builds, 5) << "the test should cross rebuilds";
}

TEST(Threads, FixedThreadCountIsBitIdentical) {
  const RunOutcome a = run(threaded(2)), b = run(threaded(2));
  EXPECT_EQ(physics(a.summary).dump(), physics(b.summary).dump());
}

// A run whose team OpenMP cannot staff (inside another active region, one active level
// allowed: StepTeam.WithoutTheThreadsOneThreadDoesEveryChunkInOrder) does every chunk on one
// thread in chunk order: the same chunks, so the full team's bits, the virial's included.
TEST(Threads, ARunWithoutItsThreadsHasTheTeamsBits) {
  const RunOutcome full = run(threaded(2));
  omp_set_max_active_levels(1);
  RunOutcome solo[2];
#pragma omp parallel num_threads(2)
  solo[omp_get_thread_num()] = run(threaded(2));
  for (const RunOutcome& s : solo) EXPECT_EQ(physics(full.summary).dump(), physics(s.summary).dump());
}

TEST(Threads, ObservablesIndependentOfThreadCount) {
  // The same trajectory and the same segment sums: every observable, its error too, the same bits.
  const RunOutcome a = run(threaded(1));
  for (const int threads : {2, 3}) {
    const RunOutcome b = run(threaded(threads));
    EXPECT_EQ(physics(a.summary).dump(), physics(b.summary).dump()) << threads << " threads";
    EXPECT_TRUE(same_bits(a.summary["P_star"]["mean"].get<double>(), b.summary["P_star"]["mean"].get<double>()));
  }
}
