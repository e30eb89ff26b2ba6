// Expansion of campaigns into runs: product, zip, ranges without float drift, log ranges,
// replicas, overrides, includes and continuation chains.
#include <gtest/gtest.h>

#include "campaign/campaign.hpp"
#include "campaign/sweep_expansion.hpp"
#include "sim/engine.hpp"
#include "test_support.hpp"

using namespace jamflow::campaign;
using jamflow::testing::ScratchDir;
using jamflow::testing::write_text;

namespace {

std::vector<Campaign> load_text(const ScratchDir& dir, const std::string& text, const std::string& name = "c.json") {
  write_text(dir / name, text);
  return load_campaigns(dir / name);
}

std::vector<double> values_of(const Campaign& c, const char* key) {
  std::vector<double> v;
  for (const auto& r : c.runs) v.push_back(r.params[key].get<double>());
  return v;
}

}  // namespace

TEST(Range, ComputesEachValueFromStartWithoutDrift) {
  const auto v = range_values(0.80, 0.85, 0.005);
  ASSERT_EQ(v.size(), 11u);
  const std::vector<double> expected = {0.8, 0.805, 0.81, 0.815, 0.82, 0.825, 0.83, 0.835, 0.84, 0.845, 0.85};
  EXPECT_EQ(v, expected);  // exact: each value is the nearest double to the decimal
  EXPECT_EQ(range_values(0.1, 0.3, 0.1), (std::vector<double>{0.1, 0.2, 0.3}));  // 0.1+2*0.1 = 0.30000000000000004
  EXPECT_EQ(range_values(0.3, 0.1, -0.1), (std::vector<double>{0.3, 0.2, 0.1}));
  EXPECT_EQ(range_values(0.0, 0.25, 0.1), (std::vector<double>{0.0, 0.1, 0.2}));  // stop not on the grid
  EXPECT_TRUE(range_values(0.0, 1.0, -0.1).empty());
  EXPECT_TRUE(range_values(0.0, 1.0, 0.0).empty());
}

TEST(Range, LogRangeIncludesBothEnds) {
  EXPECT_EQ(logrange_values(1.11e-3, 1.11e-5, 3), (std::vector<double>{1.11e-3, 1.11e-4, 1.11e-5}));
  const auto v = logrange_values(1.0, 1000.0, 4);
  EXPECT_EQ(v, (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
}

TEST(Expansion, ProductOfRangeAndListFirstItemSlowest) {
  ScratchDir d;
  const auto cs = load_text(d, R"({"name": "p", "base": {"N": 64, "e": 0.9},
    "sweep": {"product": [{"phi": {"range": {"start": 0.80, "stop": 0.85, "step": 0.005}}},
                          {"tau_c": [1.11e-3, 3.51e-4, 1.11e-4]}]}})");
  ASSERT_EQ(cs.size(), 1u);
  const Campaign& c = cs[0];
  EXPECT_EQ(c.name, "p");
  ASSERT_EQ(c.runs.size(), 33u);
  EXPECT_EQ(c.runs[0].params["tau_c"].get<double>(), 1.11e-3);
  EXPECT_EQ(c.runs[1].params["tau_c"].get<double>(), 3.51e-4);
  EXPECT_EQ(c.runs[3].params["phi"].get<double>(), 0.805);
  EXPECT_EQ(c.runs[9].params["phi"].get<double>(), 0.815);
  EXPECT_EQ(c.runs[32].params["phi"].get<double>(), 0.85);
  // Fully resolved: every engine key, defaults included, and the id is the hash of exactly that.
  for (const auto& r : c.runs) {
    EXPECT_EQ(r.params, jamflow::sim::parameters_to_json(jamflow::sim::parameters_from_json(r.params)));
    EXPECT_EQ(r.id, run_id(r.params));
    EXPECT_EQ(r.params["N"], 64);
    EXPECT_EQ(r.params["dt"].get<double>(), 0.2);
  }
}

TEST(Expansion, ZipPairsAndNestsInsideProduct) {
  ScratchDir d;
  const auto cs = load_text(d, R"({"name": "z", "base": {"N": 64},
    "sweep": {"product": [{"zip": [{"phi": [0.80, 0.82, 0.84]}, {"strain_sample": [5, 6, 7]}]},
                          {"e": [0.1, 0.9]}]}})");
  const Campaign& c = cs.at(0);
  ASSERT_EQ(c.runs.size(), 6u);
  EXPECT_EQ(values_of(c, "phi"), (std::vector<double>{0.80, 0.80, 0.82, 0.82, 0.84, 0.84}));
  EXPECT_EQ(values_of(c, "strain_sample"), (std::vector<double>{5, 5, 6, 6, 7, 7}));
  EXPECT_EQ(values_of(c, "e"), (std::vector<double>{0.1, 0.9, 0.1, 0.9, 0.1, 0.9}));
}

TEST(Expansion, NoSweepIsOneRunOfBase) {
  ScratchDir d;
  const auto cs = load_text(d, R"({"name": "one", "base": {"N": 64, "phi": 0.81}})");
  ASSERT_EQ(cs.at(0).runs.size(), 1u);
  EXPECT_EQ(cs[0].runs[0].params["phi"].get<double>(), 0.81);
  EXPECT_EQ(cs[0].run_controls["checkpoint_interval_s"], 300);
}

TEST(Expansion, ReplicasCountFromBaseSeedOrList) {
  ScratchDir d;
  auto cs = load_text(d, R"({"name": "r", "base": {"N": 64, "seed": 5}, "sweep": {"product": [{"phi": [0.8, 0.81]}]},
                             "replicas": 3})");
  ASSERT_EQ(cs.at(0).runs.size(), 6u);
  EXPECT_EQ(values_of(cs[0], "seed"), (std::vector<double>{5, 6, 7, 5, 6, 7}));
  cs = load_text(d, R"({"name": "r", "base": {"N": 64}, "replicas": [11, 42]})");
  EXPECT_EQ(values_of(cs.at(0), "seed"), (std::vector<double>{11, 42}));
  cs = load_text(d, R"({"name": "r", "base": {"N": 64}, "replicas": 2})");
  EXPECT_EQ(values_of(cs.at(0), "seed"), (std::vector<double>{1, 2}));  // base seed defaults to 1
}

TEST(Expansion, OverridesMatchRangesAndRoundedEquality) {
  ScratchDir d;
  const auto cs = load_text(d, R"({"name": "o", "base": {"N": 64, "strain_sample": 5},
    "sweep": {"product": [{"phi": {"range": {"start": 0.80, "stop": 0.85, "step": 0.01}}}]},
    "overrides": [{"where": {"phi": {"min": 0.84}}, "set": {"strain_sample": 10}},
                  {"where": {"phi": 0.8200000000000001, "N": 64}, "set": {"seed": 9}},
                  {"where": {"phi": {"max": 0.8}}, "set": {"strain_equil": 3}}]})");
  const Campaign& c = cs.at(0);
  ASSERT_EQ(c.runs.size(), 6u);
  EXPECT_EQ(values_of(c, "strain_sample"), (std::vector<double>{5, 5, 5, 5, 10, 10}));
  EXPECT_EQ(values_of(c, "seed"), (std::vector<double>{1, 1, 9, 1, 1, 1}));
  EXPECT_EQ(values_of(c, "strain_equil"), (std::vector<double>{3, 2, 2, 2, 2, 2}));
}

TEST(Expansion, SamePointWrittenTwoWaysIsOneRun) {
  ScratchDir d;
  const auto a = load_text(d, R"({"name": "a", "base": {"N": 64},
    "sweep": {"product": [{"phi": {"range": {"start": 0.80, "stop": 0.815, "step": 0.005}}}]}})", "a.json");
  const auto b = load_text(d, R"({"name": "b", "base": {"N": 64, "measure": ["temperature", "stress", "contacts", "collisions"]},
    "sweep": {"product": [{"phi": [0.8150000000000001]}]}})", "b.json");
  ASSERT_EQ(a.at(0).runs.size(), 4u);
  ASSERT_EQ(b.at(0).runs.size(), 1u);
  EXPECT_EQ(a[0].runs[3].id, b[0].runs[0].id);
  EXPECT_EQ(a[0].runs[3].params, b[0].runs[0].params);
}

TEST(Expansion, ChangedStrainSeedOrMeasureIsAnotherRun) {
  ScratchDir d;
  const auto base = load_text(d, R"({"name": "x", "base": {"N": 64}})").at(0).runs.at(0).id;
  for (const char* change : {R"("strain_sample": 6)", R"("seed": 2)", R"("measure": ["stress"])"}) {
    const auto other = load_text(d, std::string(R"({"name": "x", "base": {"N": 64, )") + change + "}}").at(0).runs.at(0).id;
    EXPECT_NE(base, other) << change;
  }
}

TEST(Expansion, IncludesLoadEveryCampaignRelativeToTheFile) {
  ScratchDir d;
  write_text(d / "figs/a.json", R"({"name": "a", "base": {"N": 64, "phi": 0.8}})");
  write_text(d / "figs/b.json", R"({"name": "b", "base": {"N": 64}, "sweep": {"product": [{"phi": [0.8, 0.82]}]}})");
  write_text(d / "figs/both.json", R"({"include": ["a.json", "b.json"]})");
  write_text(d / "all.json", R"({"name": "all", "description": "every figure", "include": ["figs/both.json"]})");
  const auto cs = load_campaigns(d / "all.json");
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[0].name, "a");
  EXPECT_EQ(cs[1].name, "b");
  EXPECT_EQ(cs[0].runs.at(0).id, cs[1].runs.at(0).id);  // the shared point is one run
  EXPECT_EQ(cs[1].file, d / "figs/b.json");
}

TEST(Expansion, ContinuationChainsAlongTheAxisWithPredecessorIds) {
  ScratchDir d;
  const auto cs = load_text(d, R"({"name": "chain", "base": {"N": 64}, "protocol": "continuation",
    "sweep": {"product": [{"tau_c": [1e-3, 1e-4]}, {"phi": [0.80, 0.82, 0.84]}]},
    "overrides": [{"where": {"phi": 0.84}, "set": {"strain_sample": 9}}]})");
  const auto& runs = cs.at(0).runs;
  ASSERT_EQ(runs.size(), 6u);
  for (int chain = 0; chain < 2; ++chain) {
    EXPECT_FALSE(runs[3 * chain].params.contains("predecessor"));
    EXPECT_EQ(runs[3 * chain + 1].params["predecessor"], runs[3 * chain].id);
    EXPECT_EQ(runs[3 * chain + 2].params["predecessor"], runs[3 * chain + 1].id);  // override kept the chain
    EXPECT_EQ(runs[3 * chain + 2].params["strain_sample"].get<double>(), 9);
  }
  // The predecessor is part of the identity: the same point as an independent run differs.
  const auto indep = load_text(d, R"({"name": "i", "base": {"N": 64, "tau_c": 1e-3, "phi": 0.82}})", "i.json");
  EXPECT_NE(indep.at(0).runs.at(0).id, runs[1].id);
}

TEST(Expansion, ContinuationAxisOtherThanPhi) {
  ScratchDir d;
  const auto cs = load_text(d, R"({"name": "c2", "base": {"N": 64}, "protocol": "continuation",
    "continuation_axis": "tau_c", "sweep": {"zip": [{"tau_c": [1e-3, 1e-4]}, {"strain_sample": [5, 6]}]}})");
  const auto& runs = cs.at(0).runs;
  ASSERT_EQ(runs.size(), 2u);
  // zip points differ in strain_sample too, so each is its own chain of one.
  EXPECT_FALSE(runs[1].params.contains("predecessor"));
  const auto cs2 = load_text(d, R"({"name": "c3", "base": {"N": 64}, "protocol": "continuation",
    "continuation_axis": "tau_c", "sweep": {"product": [{"tau_c": [1e-3, 1e-4]}]}})");
  EXPECT_EQ(cs2.at(0).runs.at(1).params["predecessor"], cs2[0].runs[0].id);
}
