// The τ_c* scaling collapse recovers φ_J and the exponents from data built from a known
// master curve: P* = τ^{−4/5} F((φ_J − φ)/τ^{2/5}), F(x) = a/(x² + x0²) — the OH law
// a (φ_J − φ)^−2 far below φ_J and a plateau a/x0² τ^{−4/5} at φ_J, as in figure scale_P_eta.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "fits/fits.hpp"
#include "synthetic.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;

namespace {

constexpr double phi_J = 0.8525, ye = 0.8, xe = 0.4;

double master(double x) { return 0.07 / (x * x + 0.05); }

Table collapse_table(unsigned long seed, double rel = 0.02) {
  Rng rng(seed);
  std::vector<double> phi, tau;
  for (double t : {1.11e-3, 2.0e-4, 3.5e-5, 1.11e-5})
    for (double p : grid(0.80, 0.86, 0.005)) phi.push_back(p), tau.push_back(t);
  TableBuilder b;
  b.column("phi", phi);
  b.column("tau_c", tau);
  b.noisy("P_star", phi, [&](std::size_t i, double p) {
    return std::pow(tau[i], -ye) * master((phi_J - p) / std::pow(tau[i], xe));
  }, rel, rng);
  return b.t;
}

}  // namespace

TEST(Collapse, RecoversPhiJWithTheoryExponents) {
  FitRequest q;
  q.model = "collapse";
  const auto r = fit(collapse_table(41), q);
  EXPECT_TRUE(within(r["phi_J"], phi_J)) << r.dump();
  EXPECT_LT(r["phi_J"]["err"].get<double>(), 2e-3);
  EXPECT_EQ(r["y_exponent"]["value"], 0.8);
  EXPECT_TRUE(r["y_exponent"]["fixed"].get<bool>());
  EXPECT_EQ(r["x_exponent"]["value"], 0.4);
  EXPECT_EQ(r["n_tau"], 4);
  // A good collapse scatters about the master curve like the 2% noise: rms of ln ≈ 0.02.
  EXPECT_LT(r["collapse_quality"]["rms_ln_residual"].get<double>(), 0.03);
  EXPECT_GT(r["p_value"].get<double>(), 0.001) << r["chi2_dof"];
}

TEST(Collapse, RecoversFreeExponents) {
  FitRequest q;
  q.model = "collapse";
  q.free_exponents = true;
  const auto r = fit(collapse_table(42), q);
  EXPECT_TRUE(within(r["phi_J"], phi_J)) << r.dump();
  EXPECT_TRUE(within(r["y_exponent"], ye)) << r.dump();
  EXPECT_TRUE(within(r["x_exponent"], xe)) << r.dump();
  EXPECT_LT(r["y_exponent"]["err"].get<double>(), 0.1);
  EXPECT_LT(r["x_exponent"]["err"].get<double>(), 0.1);
}

TEST(Collapse, EtaStarUsesSixFifths) {
  Rng rng(43);
  std::vector<double> phi, tau;
  for (double t : {1.11e-3, 1.11e-4, 1.11e-5})
    for (double p : grid(0.80, 0.86, 0.005)) phi.push_back(p), tau.push_back(t);
  TableBuilder b;
  b.column("phi", phi);
  b.column("tau_c", tau);
  b.noisy("eta_star", phi, [&](std::size_t i, double p) {
    const double x = (phi_J - p) / std::pow(tau[i], xe);
    return std::pow(tau[i], -1.2) * 0.002 / std::pow(x * x + 0.05, 1.5);
  }, 0.02, rng);
  FitRequest q;
  q.model = "collapse";
  q.y = "eta_star";
  const auto r = fit(b.t, q);
  EXPECT_EQ(r["y_exponent"]["value"], 1.2);
  EXPECT_TRUE(within(r["phi_J"], phi_J)) << r.dump();
}

TEST(Collapse, CollapsedTableFallsOnTheMasterCurve) {
  const Table t = collapse_table(44);
  FitRequest q;
  q.model = "collapse";
  const auto r = fit(t, q);
  const auto pts = collapsed_table(t, q, r);
  ASSERT_EQ(pts.size(), r["n_points"].get<std::size_t>());
  const double fit_phi = r["phi_J"]["value"].get<double>();
  int within2 = 0;
  for (const auto& p : pts) {
    EXPECT_NEAR(p.x, (fit_phi - p.phi) / std::pow(p.tau_c, 0.4), 1e-12);
    EXPECT_NEAR(p.y_err / p.y, 0.02, 0.005);  // relative error survives the scaling
    within2 += std::abs(p.y - p.master) <= 2 * p.y_err;
  }
  // About 95% of points lie within 2σ of the master curve; binomial sd over 52 points ≈ 3%.
  EXPECT_GT(static_cast<double>(within2) / pts.size(), 0.95 - 3 * 0.03);
  const std::string csv = collapsed_table_csv(t, q, r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "phi,tau_c,x,y,y_err,master");
}

TEST(Collapse, PhiJErrorMatchesScatter) {
  // Coverage over 100 realisations: the fraction whose 1σ interval holds the true φ_J is
  // 0.683 ± 3·sqrt(0.683·0.317/100) = ± 0.14 for correct errors.
  constexpr int n = 100;
  int inside = 0;
  double pull2 = 0;
  for (int k = 0; k < n; ++k) {
    FitRequest q;
    q.model = "collapse";
    const auto r = fit(collapse_table(2000 + k), q);
    const double pull = (r["phi_J"]["value"].get<double>() - phi_J) / r["phi_J"]["err"].get<double>();
    inside += std::abs(pull) <= 1;
    pull2 += pull * pull;
  }
  std::printf("collapse phi_J coverage: %d/%d inside 1 sigma, mean pull^2 %.3f\n", inside, n, pull2 / n);
  EXPECT_NEAR(inside / static_cast<double>(n), 0.6827, 3 * std::sqrt(0.6827 * 0.3173 / n));
  EXPECT_NEAR(pull2 / n, 1.0, 4 * std::sqrt(2.0 / n));
}

TEST(Collapse, OneTauValueIsBadInput) {
  TableBuilder b;
  b.column("phi", {0.80, 0.81, 0.82, 0.83, 0.84, 0.85});
  b.column("tau_c", {1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4});
  b.column("P_star", {10, 12, 15, 20, 30, 40});
  FitRequest q;
  q.model = "collapse";
  EXPECT_THROW(fit(b.t, q), FitInputError);
}
