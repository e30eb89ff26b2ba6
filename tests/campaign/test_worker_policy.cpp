// The local executor's OpenMP wait policy for its workers: passive exactly when the runs at
// once would put more OpenMP threads than cores on the machine (spinning waits then stall
// every barrier), never against the user's own choice, never for one-thread runs.

#include <gtest/gtest.h>

#include <algorithm>

#include "campaign/executors.hpp"

using namespace jamflow::campaign;

TEST(WorkerWaitPolicy, PassiveOnlyWhenThreadsOutnumberCores) {
  EXPECT_TRUE(workers_wait_passively(2, 2, 2, false));   // --jobs 2, threads 2, 2 cores
  EXPECT_TRUE(workers_wait_passively(3, 2, 4, false));   // 6 threads on 4 cores
  EXPECT_FALSE(workers_wait_passively(1, 2, 2, false));  // one 2-thread run: its own cores
  EXPECT_FALSE(workers_wait_passively(2, 2, 4, false));  // 4 threads, 4 cores
  EXPECT_FALSE(workers_wait_passively(8, 1, 2, false));  // one-thread runs open no region
  EXPECT_FALSE(workers_wait_passively(2, 2, 2, true));   // the user set OMP_WAIT_POLICY
}

TEST(WorkerWaitPolicy, EnvironmentKeepsTheParentsAndAddsThePolicy) {
  const char* base[] = {"HOME=/root", "PATH=/usr/bin", nullptr};
  const auto plain = worker_environment(base, false);
  EXPECT_EQ(plain, (std::vector<std::string>{"HOME=/root", "PATH=/usr/bin"}));
  const auto passive = worker_environment(base, true);
  ASSERT_EQ(passive.size(), 3u);
  EXPECT_EQ(passive.back(), "OMP_WAIT_POLICY=passive");
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), passive.begin()));
}
