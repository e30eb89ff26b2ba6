// The run's thread team (step_team.hpp): its barrier orders every member's writes before
// every member's reads, its ordered loop goes in chunk order, its waits sleep and wake
// (passive policy, long gaps between bodies), an exception leaves the team dismissed, and
// a team OpenMP cannot staff runs every chunk on one thread.

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sim/step_team.hpp"

using namespace jamflow::sim;

namespace {

/// `rounds` bodies of `phases` barriers each: in phase k every chunk writes its slot, and
/// after the barrier every chunk reads all slots of phase k. Returns the slots found wrong.
long long wrong_reads_over_barriers(int threads, int rounds, int phases) {
  std::vector<long long> slot(static_cast<std::size_t>(threads), -1);
  std::atomic<long long> wrong{0};
  with_team(threads, [&] {
    for (int r = 0; r < rounds; ++r)
      run_in_team(threads, [&](const TeamMember& team) {
        for (int k = 0; k < phases; ++k) {
          const long long stamp = static_cast<long long>(r) * phases + k;
          team.each(threads, [&](int c) { slot[c] = stamp * threads + c; });
          team.barrier();
          team.each(threads, [&](int) {
            for (int c = 0; c < threads; ++c)
              if (slot[c] != stamp * threads + c) ++wrong;
          });
          team.barrier();  // nobody writes phase k + 1 before everyone has read phase k
        }
      });
  });
  return wrong.load();
}

}  // namespace

TEST(StepTeam, BarrierOrdersEveryWriteBeforeEveryRead) {
  // 2 threads (as many as the machine's cores here), 3 and 5 (more than cores: the waits sleep).
  EXPECT_EQ(wrong_reads_over_barriers(2, 2000, 5), 0);
  EXPECT_EQ(wrong_reads_over_barriers(3, 200, 5), 0);
  EXPECT_EQ(wrong_reads_over_barriers(5, 50, 5), 0);
}

TEST(StepTeam, OrderedLoopRunsInChunkOrderEveryTime) {
  for (const int threads : {2, 4}) {
    std::vector<int> order;
    with_team(threads, [&] {
      for (int r = 0; r < 500; ++r)
        run_in_team(threads, [&](const TeamMember& team) {
          team.each_in_order(threads, [&](int c) { order.push_back(c); });  // unguarded: the turn is the lock
        });
    });
    ASSERT_EQ(order.size(), 500u * threads);
    for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], static_cast<int>(k % threads)) << k;
  }
}

TEST(StepTeam, SleepingMembersWakeForTheNextBody) {
  // A gap of 5 ms between bodies outlasts the 1 ms spin; passive waits sleep at once.
  for (const bool passive : {false, true}) {
    if (passive) setenv("OMP_WAIT_POLICY", "passive", 1);
    std::atomic<int> ran{0};
    with_team(2, [&] {
      for (int r = 0; r < 20; ++r) {
        run_in_team(2, [&](const TeamMember& team) {
          team.each(2, [&](int) { ++ran; });
          team.barrier();
        });
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
    EXPECT_EQ(ran.load(), 40) << passive;
    if (passive) unsetenv("OMP_WAIT_POLICY");
  }
}

TEST(StepTeam, AnExceptionInTheLeadersWorkDismissesTheTeam) {
  EXPECT_THROW(with_team(2, [] {
                 run_in_team(2, [](const TeamMember& team) { team.barrier(); });
                 throw std::runtime_error("checkpoint failed");
               }),
               std::runtime_error);
  EXPECT_EQ(current_team(), nullptr);
  int chunks_done = 0;
  std::atomic<int> done{0};
  with_team(2, [&] {
    ASSERT_NE(current_team(), nullptr);
    run_in_team(2, [&](const TeamMember& team) { team.each(2, [&](int) { ++done; }); });
    chunks_done = done.load();
  });
  EXPECT_EQ(chunks_done, 2);
}

TEST(StepTeam, WithoutTheThreadsOneThreadDoesEveryChunkInOrder) {
  // Inside another active OpenMP region (one active level allowed) a team gets one thread.
  omp_set_max_active_levels(1);
  std::vector<int> order[2];
  int members[2] = {0, 0};
#pragma omp parallel num_threads(2)
  {
    const int outer = omp_get_thread_num();
    run_in_team(3, [&](const TeamMember& team) {
      members[outer] = team.size();
      team.each(3, [&](int c) { order[outer].push_back(c); });
      team.barrier();
      team.each_in_order(3, [&](int c) { order[outer].push_back(10 + c); });
    });
  }
  for (int outer : {0, 1}) {
    EXPECT_EQ(members[outer], 1);
    EXPECT_EQ(order[outer], (std::vector<int>{0, 1, 2, 10, 11, 12}));
  }
}
