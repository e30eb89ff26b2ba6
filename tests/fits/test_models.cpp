// Every divergence-law model recovers known parameters from synthetic data (fixed seed,
// 2–3% noise with honest error bars) within 3 standard errors, and reports χ²/dof inside the
// central 99.8% of the χ² distribution for its dof.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "fits/fits.hpp"
#include "fits/least_squares.hpp"
#include "fits/theory.hpp"
#include "synthetic.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;
namespace th = jamflow::fits::theory;

namespace {

// χ² of a correct model lies outside [q(0.001), q(0.999)] with probability 0.2%.
void expect_plausible_chi2(const nlohmann::json& r) {
  const int dof = r.at("dof").get<int>();
  const double chi2 = r.at("chi2").get<double>();
  const double p = chi2_p_value(chi2, dof);
  EXPECT_GT(p, 0.001) << "chi2 " << chi2 << " dof " << dof;
  EXPECT_LT(p, 0.999) << "chi2 " << chi2 << " dof " << dof;
}

// The −1 laws (eqs. Pd:eq, etad:eq) below φ_max = 0.841.
Table minus1_table(unsigned long seed, double rel = 0.02) {
  Rng rng(seed);
  const auto phi = grid(0.60, 0.80, 0.01);
  TableBuilder b;
  b.column("phi", phi);
  b.noisy("P_star", phi, [](std::size_t, double x) { return th::P_d_star(x, 0.841, 1.682); }, rel, rng);
  b.noisy("eta_star", phi, [](std::size_t, double x) { return th::eta_d_star(x, 0.841, 7.0); }, rel, rng);
  return b.t;
}

// The OH laws (eqs. scaling:P, scaling:eta) below φ_J = 0.8525.
Table oh_table(unsigned long seed, double rel = 0.03) {
  Rng rng(seed);
  const auto phi = grid(0.80, 0.85, 0.0025);
  TableBuilder b;
  b.column("phi", phi);
  b.noisy("P_star", phi, [](std::size_t, double x) { return th::P_J_star(x, 0.8525, 0.07); }, rel, rng);
  b.noisy("eta_star", phi, [](std::size_t, double x) { return th::eta_J_star(x, 0.8525, 0.002); }, rel, rng);
  return b.t;
}

FitRequest request(const std::string& model, std::pair<double, double> window) {
  FitRequest r;
  r.model = model;
  r.window = window;
  return r;
}

}  // namespace

TEST(Models, PdRecoversPhiMaxAndA) {
  const auto r = fit(minus1_table(1), request("P_d", {0.6, 0.8}));
  EXPECT_TRUE(within(r["phi_max"], 0.841)) << r.dump();
  EXPECT_TRUE(within(r["A"], 1.682)) << r.dump();
  EXPECT_EQ(r["n_points"], 21);
  EXPECT_EQ(r["window"][0], 0.6);
  expect_plausible_chi2(r);
  // A 2% error on 21 points cannot leave φ_max uncertain by more than a few 1e-3.
  EXPECT_LT(r["phi_max"]["err"].get<double>(), 0.01);
}

TEST(Models, PdWithATiedToTwicePhiMax) {
  FitRequest q = request("P_d", {0.6, 0.8});
  q.fixed["A/phi_max"] = 2.0;
  const auto r = fit(minus1_table(2), q);
  EXPECT_TRUE(within(r["phi_max"], 0.841)) << r.dump();
  EXPECT_DOUBLE_EQ(r["A"]["value"].get<double>(), 2 * r["phi_max"]["value"].get<double>());
  EXPECT_DOUBLE_EQ(r["A"]["err"].get<double>(), 2 * r["phi_max"]["err"].get<double>());
  EXPECT_EQ(r["A"]["tied"], "2*phi_max");
  EXPECT_EQ(r["dof"], 20);  // one free parameter
}

TEST(Models, EtaDRecoversPhiMaxAndB) {
  const auto r = fit(minus1_table(3), request("eta_d", {0.6, 0.8}));
  EXPECT_TRUE(within(r["phi_max"], 0.841)) << r.dump();
  EXPECT_TRUE(within(r["B"], 7.0)) << r.dump();
  expect_plausible_chi2(r);
}

TEST(Models, PJRecoversPhiJAndA) {
  const auto r = fit(oh_table(4), request("P_J", {0.8, 0.85}));
  EXPECT_TRUE(within(r["phi_J"], 0.8525)) << r.dump();
  EXPECT_TRUE(within(r["a"], 0.07)) << r.dump();
  expect_plausible_chi2(r);
  EXPECT_FALSE(r["errors_scaled"]["scaled"].get<bool>());
}

TEST(Models, EtaJRecoversPhiJAndB) {
  const auto r = fit(oh_table(5), request("eta_J", {0.8, 0.85}));
  EXPECT_TRUE(within(r["phi_J"], 0.8525)) << r.dump();
  EXPECT_TRUE(within(r["b"], 0.002)) << r.dump();
  expect_plausible_chi2(r);
}

TEST(Models, PowerLawRecoversExponent) {
  const auto r = fit(oh_table(6, 0.02), request("power_law", {0.8, 0.85}));
  EXPECT_TRUE(within(r["phi_c"], 0.8525)) << r.dump();
  EXPECT_TRUE(within(r["c"], 0.07)) << r.dump();
  EXPECT_TRUE(within(r["x"], 2.0)) << r.dump();
  EXPECT_LT(r["x"]["err"].get<double>(), 0.5);
  expect_plausible_chi2(r);
}

TEST(Models, JointPJEtaJSharesPhiJ) {
  const auto r = fit(oh_table(7), request("P_J+eta_J", {0.8, 0.85}));
  EXPECT_TRUE(within(r["phi_J"], 0.8525)) << r.dump();
  EXPECT_TRUE(within(r["a"], 0.07)) << r.dump();
  EXPECT_TRUE(within(r["b"], 0.002)) << r.dump();
  EXPECT_EQ(r["n_points"], 42);  // both curves
  EXPECT_EQ(r["dof"], 39);
  expect_plausible_chi2(r);
  // Sharing φ_J between two curves beats either alone.
  const auto p_only = fit(oh_table(7), request("P_J", {0.8, 0.85}));
  EXPECT_LT(r["phi_J"]["err"].get<double>(), p_only["phi_J"]["err"].get<double>());
}

TEST(Models, JointPdEtaDSharesPhiMax) {
  const auto r = fit(minus1_table(8), request("P_d+eta_d", {0.6, 0.8}));
  EXPECT_TRUE(within(r["phi_max"], 0.841)) << r.dump();
  EXPECT_TRUE(within(r["A"], 1.682)) << r.dump();
  EXPECT_TRUE(within(r["B"], 7.0)) << r.dump();
  expect_plausible_chi2(r);
}

TEST(Models, FixedCriticalDensityLeavesThePrefactor) {
  FitRequest q = request("P_J", {0.8, 0.85});
  q.fixed["phi_J"] = 0.8525;
  const auto r = fit(oh_table(9), q);
  EXPECT_EQ(r["phi_J"]["value"], 0.8525);
  EXPECT_EQ(r["phi_J"]["err"], 0.0);
  EXPECT_TRUE(r["phi_J"]["fixed"].get<bool>());
  EXPECT_TRUE(within(r["a"], 0.07)) << r.dump();
  // With φ_J known, a is a linear parameter: its error is ≈ 3%/sqrt(21) of a, give or take.
  EXPECT_LT(r["a"]["err"].get<double>(), 0.07 * 0.03);
}

TEST(Models, ErrorsScaledWhenErrorBarsAreTooSmall) {
  // Noise 3%, error bars claiming 1%: χ²/dof ≈ 9, so errors must be scaled by ≈ 3.
  Rng rng(10);
  const auto phi = grid(0.80, 0.85, 0.0025);
  std::vector<double> y, e;
  for (double x : phi) {
    const double t = th::P_J_star(x, 0.8525, 0.07);
    y.push_back(t * (1 + 0.03 * rng.normal()));
    e.push_back(0.01 * t);
  }
  TableBuilder b;
  b.column("phi", phi);
  b.column("P_star", y);
  b.column("P_star_err", e);
  const auto r = fit(b.t, request("P_J", {0.8, 0.85}));
  EXPECT_TRUE(r["errors_scaled"]["scaled"].get<bool>()) << r.dump();
  const double f = r["errors_scaled"]["factor"].get<double>();
  EXPECT_NEAR(f, std::sqrt(r["chi2_dof"].get<double>()), 1e-12);
  EXPECT_GT(f, 2.0);
  EXPECT_TRUE(within(r["phi_J"], 0.8525)) << r.dump();
}

TEST(Models, NoErrorColumnMeansUnitWeightsAndScaledErrors) {
  // Unit weights are right for homoscedastic noise: absolute σ = 0.3 on P_d* ∈ [7, 41].
  Rng rng(11);
  const auto phi = grid(0.60, 0.80, 0.01);
  std::vector<double> y;
  for (double x : phi) y.push_back(th::P_d_star(x, 0.841, 1.682) + 0.3 * rng.normal());
  TableBuilder b;
  b.column("phi", phi);
  b.column("P_star", y);
  const auto r = fit(b.t, request("P_d", {0.6, 0.8}));
  EXPECT_TRUE(r["errors_scaled"]["scaled"].get<bool>());
  EXPECT_TRUE(within(r["phi_max"], 0.841)) << r.dump();
  EXPECT_TRUE(within(r["A"], 1.682)) << r.dump();
  // The scale factor estimates σ = 0.3: sqrt(χ²/19) has relative sd ≈ 1/sqrt(38) = 0.16.
  EXPECT_NEAR(r["errors_scaled"]["factor"].get<double>(), 0.3, 3 * 0.16 * 0.3);
}

TEST(Models, OHLawsSharePhiJAcrossRestitutions) {
  // e = 0.9 (a = 0.07, b = 0.002) and e = 0.99 (a = 0.035, b = 0.0015), one φ_J = 0.8525,
  // as in the paper's table of prefactors.
  Table t;
  for (auto [e, a, bb] : {std::tuple{0.9, 0.07, 0.002}, std::tuple{0.99, 0.035, 0.0015}}) {
    Rng rng(e == 0.9 ? 12 : 13);
    const auto phi = grid(0.80, 0.85, 0.0025);
    TableBuilder b;
    b.column("e", std::vector<double>(phi.size(), e));
    b.column("phi", phi);
    b.noisy("P_star", phi, [a = a](std::size_t, double x) { return th::P_J_star(x, 0.8525, a); }, 0.03, rng);
    b.noisy("eta_star", phi, [bb = bb](std::size_t, double x) { return th::eta_J_star(x, 0.8525, bb); }, 0.03, rng);
    if (t.columns.empty()) t.columns = b.t.columns;
    t.rows.insert(t.rows.end(), b.t.rows.begin(), b.t.rows.end());
  }
  const auto r = fit(t, request("P_J+eta_J", {0.8, 0.85}));
  EXPECT_TRUE(within(r["phi_J"], 0.8525)) << r.dump();
  ASSERT_EQ(r["by_e"].size(), 2u);
  EXPECT_EQ(r["by_e"][0]["e"], 0.9);
  EXPECT_TRUE(within(r["by_e"][0]["a"], 0.07)) << r.dump();
  EXPECT_TRUE(within(r["by_e"][0]["b"], 0.002)) << r.dump();
  EXPECT_TRUE(within(r["by_e"][1]["a"], 0.035)) << r.dump();
  EXPECT_TRUE(within(r["by_e"][1]["b"], 0.0015)) << r.dump();
  EXPECT_EQ(r["n_points"], 84);
  EXPECT_EQ(r["dof"], 84 - 5);
  expect_plausible_chi2(r);
  // φ_max depends on e: the −1 laws refuse several e.
  EXPECT_THROW(fit(t, request("P_d", {0.8, 0.85})), FitInputError);
  // The plot data has one block of rows per e.
  FitRequest q = request("P_J+eta_J", {0.8, 0.85});
  const std::string csv = plot_data_csv(t, q, r, 10);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "e,phi,P_star,eta_star");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
}

TEST(Models, SeveralTauValuesInOneCurveIsBadInput) {
  Table t = oh_table(14);
  t.columns.push_back("tau_c");
  for (std::size_t i = 0; i < t.rows.size(); ++i) t.rows[i].push_back(i % 2 ? "1e-4" : "1e-5");
  EXPECT_THROW(fit(t, request("P_J", {0.8, 0.85})), FitInputError);
  EXPECT_NO_THROW(fit(t.where("tau_c", "1e-5"), request("P_J", {0.8, 0.85})));
}
