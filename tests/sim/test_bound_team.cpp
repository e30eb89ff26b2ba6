// A team whose threads OpenMP binds to CPUs (run with GOMP_CPU_AFFINITY=0,1, as ctest does):
// the calling thread's mask is then one CPU, but the process has two, so the team's waits
// must spin as an unbound team's do. They slept at every barrier when the count came from
// the thread's mask (N = 20000, 2 bound threads: 3.0e8 particle-steps/s against 3.4e8).

#include <gtest/gtest.h>
#include <omp.h>
#include <sched.h>

#include <cstdlib>

#include "sim/step_team.hpp"

using namespace jamflow::sim;

TEST(BoundTeam, SpinsLikeAnUnboundTeam) {
  if (omp_get_num_procs() < 2) GTEST_SKIP() << "one CPU: a team of two sleeps, bound or not";
  if (std::getenv("OMP_WAIT_POLICY")) GTEST_SKIP() << "a wait policy is set";
#pragma omp parallel num_threads(2)
  {}  // (libgomp binds the initial thread by its first region at the latest)
  cpu_set_t mask;
  ASSERT_EQ(sched_getaffinity(0, sizeof mask, &mask), 0);
  if (CPU_COUNT(&mask) != 1) GTEST_SKIP() << "the thread is not bound (CPUs 0 and 1 not both this process's?)";
  EXPECT_TRUE(StepTeam(2).spins());
  EXPECT_FALSE(StepTeam(omp_get_num_procs() + 1).spins()) << "more threads than CPUs sleep at once";
}
