// `jamflow plan`'s per-run speed model (campaign/plan_speed.hpp): the built-in table against φ
// and N, its scaling by the workspace's done runs of the nearest φ, and the plan's core-hours
// as the sum over runs of particle-steps / that run's speed. Counted, not timed.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "campaign/campaign.hpp"
#include "campaign/plan_speed.hpp"
#include "sim/engine.hpp"
#include "test_support.hpp"

using namespace jamflow::campaign;
using namespace jamflow::testing;

TEST(PlanSpeed, TableAtItsPointsBetweenAndBeyond) {
  // edf13af, one thread, the median of five runs: README "Speed", "Engine of c649398 and edf13af".
  EXPECT_DOUBLE_EQ(table_speed(0.50, 2401), 3.45e8);
  EXPECT_DOUBLE_EQ(table_speed(0.80, 2401), 2.19e8);
  EXPECT_DOUBLE_EQ(table_speed(0.82, 2401), 1.80e8);
  EXPECT_DOUBLE_EQ(table_speed(0.84, 2401), 1.01e8);
  EXPECT_DOUBLE_EQ(table_speed(0.86, 2401), 6.68e7);
  EXPECT_DOUBLE_EQ(table_speed(0.90, 2401), 5.24e7);
  EXPECT_NEAR(table_speed(0.88, 2401), std::sqrt(6.68e7 * 5.24e7), 1e-6 * 5e7);
  EXPECT_NEAR(table_speed(0.83, 2401), std::sqrt(1.80e8 * 1.01e8), 1e-6 * 1e8);  // log-linear in φ
  EXPECT_NEAR(table_speed(0.65, 2401), std::sqrt(3.45e8 * 2.19e8), 1e-6 * 2e8);
  EXPECT_NEAR(table_speed(0.80, 20000), 2.02e8, 1e-6 * 1.7e8);
  EXPECT_NEAR(table_speed(0.80, 200000), 1.75e8, 1e-6 * 1.75e8);
  EXPECT_NEAR(table_speed(0.84, 20000), 1.01e8 * 2.02 / 2.19, 1e-6 * 7e7);  // φ and N factorise
  EXPECT_NEAR(table_speed(0.80, std::sqrt(2401.0 * 20000)), std::sqrt(2.19e8 * 2.02e8), 1e-6 * 1.5e8);  // log-log in N
  EXPECT_DOUBLE_EQ(table_speed(0.30, 2401), 3.45e8);  // clamped at the ends
  EXPECT_DOUBLE_EQ(table_speed(0.95, 2401), 5.24e7);
  EXPECT_NEAR(table_speed(0.80, 64), 1.70e8, 1e-6 * 1.4e8);  // small boxes: the step's fixed costs
  EXPECT_NEAR(table_speed(0.80, 128), std::sqrt(1.70e8 * 2.03e8), 1e-6 * 1.5e8);
  EXPECT_NEAR(table_speed(0.80, 16), table_speed(0.80, 64), 1e-6 * 1.4e8);
  EXPECT_NEAR(table_speed(0.80, 1e6), 1.75e8, 1e-6 * 1.75e8);
  EXPECT_NE(SpeedModel{}.source().find("assumed"), std::string::npos);
}

// Done runs at φ = 0.80 measured 2× the table, at 0.84 0.5× (another machine, other Δt): each
// new run takes the ratio of the done runs of its nearest φ (the median over them).
TEST(PlanSpeed, DoneRunsScaleTheTableAtTheNearestPhi) {
  SpeedModel m;
  m.samples = {{0.80, 2401, 2 * 2.19e8}, {0.80, 20000, 2 * 2.02e8}, {0.80, 2401, 9e9},  // an outlier: the median ignores it
               {0.84, 2401, 0.5 * 1.01e8}};
  EXPECT_NEAR(m.speed(0.80, 2401), 2 * 2.19e8, 1);
  EXPECT_NEAR(m.speed(0.81, 8000), 2 * table_speed(0.81, 8000), 1);
  EXPECT_NEAR(m.speed(0.84, 8000), 0.5 * table_speed(0.84, 8000), 1);
  EXPECT_NEAR(m.speed(0.90, 2401), 0.5 * 5.24e7, 1);
  EXPECT_NE(m.source().find("measured"), std::string::npos);
  EXPECT_NE(m.source().find("4 done run(s)"), std::string::npos);
}

// A done run's rate per core: its particle-steps over its CPU seconds, so a run that waited for
// a core half the time (wall twice its CPU) still measures the engine, not the queue.
TEST(PlanSpeed, DoneRunRateIsPerCpuSecond) {
  const nlohmann::json loaded = {{"particle_steps_per_s", 5e7}, {"wall_s", 20.0}, {"cpu_s", 10.0}};
  EXPECT_DOUBLE_EQ(measured_rate(loaded, 1), 1e8);
  const nlohmann::json team = {{"particle_steps_per_s", 3e8}, {"wall_s", 10.0}, {"cpu_s", 20.0}};  // 2 threads, 1.5x
  EXPECT_DOUBLE_EQ(measured_rate(team, 2), 1.5e8);
  EXPECT_DOUBLE_EQ(measured_rate({{"particle_steps_per_s", 3e8}, {"wall_s", 10.0}}, 2), 1.5e8);  // before cpu_s
  EXPECT_DOUBLE_EQ(measured_rate({{"wall_s", 10.0}, {"cpu_s", 20.0}}, 1), 0);
}

// A campaign over φ = 0.80 and 0.84 without a workspace: its core-hours are the table's, run by
// run, and not those of one speed for both (the 0.84 run costs 2.0× the 0.80 one).
TEST(PlanSpeed, PlanCoreHoursAreTheSumOverRunsOfTheirOwnSpeed) {
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "mix", "base": {"N": 2401, "strain_equil": 1, "strain_sample": 3, "tau_c": 1.11e-3},
    "sweep": {"product": [{"phi": [0.80, 0.84]}]}})");
  const nlohmann::json plan = plan_json(load_campaigns(d / "c.json"), d / "ws");
  double expected = 0, steps = 0;
  for (const double phi : {0.80, 0.84}) {
    nlohmann::json p = {{"N", 2401}, {"phi", phi}, {"tau_c", 1.11e-3}};
    const jamflow::sim::Parameters q = jamflow::sim::parameters_from_json(p);
    const double s = 2401 * std::ceil(4 / (jamflow::sim::derive(q).gamma_dot * q.dt));
    steps += s;
    expected += s / table_speed(phi, 2401) / 3600;
  }
  EXPECT_NEAR(plan["total"]["particle_steps"][0].get<double>(), steps, 1e-9 * steps);
  EXPECT_NEAR(plan["total"]["core_hours"][0].get<double>(), expected, 1e-9 * expected);
  EXPECT_NEAR(plan["campaigns"][0]["core_hours"][0].get<double>(), expected, 1e-9 * expected);
  EXPECT_NEAR(plan["total"]["particle_steps_per_s"].get<double>(), steps / (expected * 3600), 1e-6 * 1e8);
  EXPECT_NE(plan["total"]["speed_source"].get<std::string>().find("assumed"), std::string::npos);
}

// A plan row names every key the campaign varies: runs that differ only in dt (or dispersity)
// must not print as the same line.
TEST(PlanRows, NameEveryKeyTheCampaignVaries) {
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "dts", "base": {"N": 64, "phi": 0.8, "strain_equil": 0.1, "strain_sample": 0.1},
    "sweep": {"product": [{"dt": [0.02, 0.2]}, {"dispersity": ["mono", "bi"]}]}})");
  const nlohmann::json plan = plan_json(load_campaigns(d / "c.json"), d / "ws");
  std::set<std::string> rows;
  for (const auto& r : plan["campaigns"][0]["to_create"]) rows.insert(r["params"].get<std::string>());
  EXPECT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows.count("N=64 dispersity=bi dt=0.02 e=0.9 phi=0.8 seed=1 tau_c=0.00111"), 1u) << *rows.begin();
}
