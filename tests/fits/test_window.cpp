// Automatic window selection on data that follow the −1 law up to φ_× = 0.80 and the OH law
// above: the P_d window must stop at the crossover, the P_J window must start there.
#include <gtest/gtest.h>

#include "crossover_data.hpp"
#include "fits/fits.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;

namespace {
Table switching(unsigned long seed) {
  Rng rng(seed);
  TableBuilder b;
  add_switching(b, 0.80, rng);
  return b.t;
}
}  // namespace

TEST(Window, MinusOneLawWindowStopsAtTheCrossover) {
  FitRequest q;
  q.model = "P_d";
  const auto r = fit(switching(21), q);
  EXPECT_EQ(r["window"][0], 0.70);
  // At 0.805 the OH branch is 7% (3.5σ) above the −1 law, at 0.81 15%: a window reaching
  // past 0.805 has an unacceptable χ².
  EXPECT_GE(r["window"][1].get<double>(), 0.79);
  EXPECT_LE(r["window"][1].get<double>(), 0.805);
  EXPECT_EQ(r["n_points"].get<int>(), static_cast<int>(r["points_used"].size()));
  EXPECT_NE(r["window_selection"].get<std::string>().find("automatic"), std::string::npos);
  EXPECT_TRUE(within(r["phi_max"], 0.841)) << r.dump();
}

TEST(Window, OHLawWindowStartsAtTheCrossover) {
  FitRequest q;
  q.model = "P_J";
  const auto r = fit(switching(22), q);
  EXPECT_EQ(r["window"][1], 0.85);
  EXPECT_GE(r["window"][0].get<double>(), 0.795);
  EXPECT_LE(r["window"][0].get<double>(), 0.81);
  EXPECT_TRUE(within(r["phi_J"], 0.8525)) << r.dump();
}

TEST(Window, WholeRangeWhenTheLawHoldsEverywhere) {
  Rng rng(23);
  const auto phi = grid(0.60, 0.80, 0.01);
  TableBuilder b;
  b.column("phi", phi);
  b.noisy("P_star", phi, [](std::size_t, double x) { return 1.682 / (0.841 - x); }, 0.02, rng);
  FitRequest q;
  q.model = "P_d";
  const auto r = fit(b.t, q);
  EXPECT_EQ(r["n_points"], 21);
  EXPECT_EQ(r["window"][0], 0.6);
  EXPECT_EQ(r["window"][1], 0.8);
}
