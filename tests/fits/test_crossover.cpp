// Crossover classification finds a known switch from the −1 law to the OH law, with a
// bootstrap error that covers the truth, and τ_ω* ≈ 0.01 at the boundary.
#include <gtest/gtest.h>

#include "crossover_data.hpp"
#include "fits/fits.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;

TEST(Crossover, FindsAKnownCrossover) {
  Rng rng(31);
  TableBuilder b;
  add_switching(b, 0.80, rng);
  FitRequest q;
  q.model = "crossover";
  const auto r = fit(b.t, q);
  ASSERT_TRUE(r.contains("phi_cross")) << r.dump();
  const double err = r["phi_cross"]["err"].get<double>();
  EXPECT_TRUE(within(r["phi_cross"], 0.80)) << r.dump();
  // The grid step is 0.005: the bootstrap error must be of that order, not zero, not huge.
  EXPECT_GT(err, 1e-4);
  EXPECT_LT(err, 0.01);
  EXPECT_TRUE(within(r["tau_omega_star_at_cross"], 0.01)) << r["tau_omega_star_at_cross"].dump();
  EXPECT_TRUE(within(r["crossover"][0]["OH"]["phi_J"], 0.8525)) << r.dump();
  EXPECT_TRUE(within(r["crossover"][0]["minus1"]["phi_max"], 0.841)) << r.dump();
  EXPECT_EQ(r["n_points"], 31);
}

TEST(Crossover, OneResultPerRestitution) {
  // e = 0.9 switches at 0.80, e = 0.99 at 0.83 (the OH region narrows as e → 1).
  Table t;
  for (auto [e, phi_x] : {std::pair{0.9, 0.80}, std::pair{0.99, 0.83}}) {
    Rng rng(e == 0.9 ? 32 : 33);
    TableBuilder b;
    add_switching(b, phi_x, rng);
    b.column("e", std::vector<double>(b.t.rows.size(), e));
    if (t.columns.empty()) t.columns = b.t.columns;
    t.rows.insert(t.rows.end(), b.t.rows.begin(), b.t.rows.end());
  }
  FitRequest q;
  q.model = "crossover";
  const auto r = fit(t, q);
  ASSERT_EQ(r["crossover"].size(), 2u);
  EXPECT_FALSE(r.contains("phi_cross"));  // only with a single e
  EXPECT_EQ(r["crossover"][0]["e"], 0.9);
  EXPECT_EQ(r["crossover"][1]["e"], 0.99);
  EXPECT_TRUE(within(r["crossover"][0]["phi_cross"], 0.80)) << r.dump();
  EXPECT_TRUE(within(r["crossover"][1]["phi_cross"], 0.83)) << r.dump();
  EXPECT_EQ(r["n_points"], 62);
}

TEST(Crossover, SeveralTauValuesInOneCurveIsBadInput) {
  Rng rng(34);
  TableBuilder b;
  add_switching(b, 0.80, rng);
  std::vector<double> tau(b.t.rows.size(), 1e-5);
  tau[0] = 1e-4;
  b.column("tau_c", tau);
  FitRequest q;
  q.model = "crossover";
  EXPECT_THROW(fit(b.t, q), FitInputError);
}
