// OpenMP inside one run: bit-identical for a fixed thread count, and independent of the
// thread count up to round-off of the force sums.

#include <gtest/gtest.h>

#include "random_state.hpp"
#include "sim/engine.hpp"
#include "sim/neighbour_list.hpp"
#include "sim/pair_forces.hpp"

using namespace jamflow::sim;
using jamflow::sim::testing::random_state;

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
}  // namespace

TEST(Threads, ForcesAgreeToRoundOffAcrossThreadCounts) {
  State one = random_state(3000, 0.8, 21);
  build_neighbour_list(one);
  State two = one;
  one.threads = 1;
  two.threads = 2;
  const SpringDashpot law{0.1};
  const PairSums a = compute_pair_forces(one, law, true, true), b = compute_pair_forces(two, law, true, true);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.new_contacts, b.new_contacts);
  EXPECT_NEAR(a.virial_trace, b.virial_trace, 1e-12 * std::abs(a.virial_trace));
  for (int k = 0; k < one.N; ++k) {
    EXPECT_NEAR(one.fx[k], two.fx[k], 1e-14);
    EXPECT_NEAR(one.fy[k], two.fy[k], 1e-14);
  }
}

TEST(Threads, FixedThreadCountIsBitIdentical) {
  const RunOutcome a = run(threaded(2)), b = run(threaded(2));
  EXPECT_EQ(physics(a.summary).dump(), physics(b.summary).dump());
}

TEST(Threads, ObservablesIndependentOfThreadCount) {
  // Round-off differences grow chaotically, so the runs agree statistically, not bitwise.
  const RunOutcome a = run(threaded(1)), b = run(threaded(2));
  for (const char* key : {"P_star", "T", "Z"}) {
    const double ma = a.summary[key]["mean"], mb = b.summary[key]["mean"];
    const double ea = a.summary[key]["err"], eb = b.summary[key]["err"];
    EXPECT_NEAR(ma, mb, 4 * std::hypot(ea, eb)) << key;
  }
}
