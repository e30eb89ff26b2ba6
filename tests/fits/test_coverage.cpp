// Coverage: over many synthetic realisations, the reported standard errors agree with the
// scatter of the fitted values. For an unbiased estimator with correct errors the fraction
// of realisations whose 1σ interval covers the truth is 0.6827; over n realisations its
// binomial standard deviation is sqrt(0.6827·0.3173/n), and the test allows 3 of those.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fits/fits.hpp"
#include "fits/theory.hpp"
#include "synthetic.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;
namespace th = jamflow::fits::theory;

namespace {

constexpr double p1 = 0.682689492;

struct Coverage {
  int inside = 0, total = 0;
  double sum_pull2 = 0;  // Σ ((value − truth)/err)²: its mean should be ≈ 1
  void add(const nlohmann::json& p, double truth) {
    const double pull = (p["value"].get<double>() - truth) / p["err"].get<double>();
    inside += std::abs(pull) <= 1.0;
    sum_pull2 += pull * pull;
    ++total;
  }
  double fraction() const { return static_cast<double>(inside) / total; }
  double tolerance() const { return 3 * std::sqrt(p1 * (1 - p1) / total); }
};

template <class Make>
void check_coverage(const std::string& model, std::pair<double, double> window, int n, Make make,
                    const std::vector<std::pair<std::string, double>>& truths) {
  std::vector<Coverage> cov(truths.size());
  for (int k = 0; k < n; ++k) {
    FitRequest q;
    q.model = model;
    q.window = window;
    const auto r = fit(make(1000 + k), q);
    for (std::size_t i = 0; i < truths.size(); ++i) cov[i].add(r[truths[i].first], truths[i].second);
  }
  for (std::size_t i = 0; i < truths.size(); ++i) {
    std::printf("%s %s coverage: %d/%d inside 1 sigma, mean pull^2 %.3f\n", model.c_str(),
                truths[i].first.c_str(), cov[i].inside, cov[i].total, cov[i].sum_pull2 / n);
    EXPECT_NEAR(cov[i].fraction(), p1, cov[i].tolerance())
        << model << " " << truths[i].first << ": " << cov[i].inside << "/" << cov[i].total;
    // Mean squared pull: χ²_n/n has sd sqrt(2/n); allow 4 of those (heavier tails of a
    // nonlinear estimator included).
    EXPECT_NEAR(cov[i].sum_pull2 / n, 1.0, 4 * std::sqrt(2.0 / n)) << model << " " << truths[i].first;
  }
}

}  // namespace

TEST(Coverage, PJErrorsMatchScatter) {
  check_coverage("P_J", {0.8, 0.85}, 400,
                 [](unsigned long seed) {
                   Rng rng(seed);
                   const auto phi = grid(0.80, 0.85, 0.0025);
                   TableBuilder b;
                   b.column("phi", phi);
                   b.noisy("P_star", phi, [](std::size_t, double x) { return th::P_J_star(x, 0.8525, 0.07); }, 0.03, rng);
                   return b.t;
                 },
                 {{"phi_J", 0.8525}, {"a", 0.07}});
}

TEST(Coverage, PdErrorsMatchScatter) {
  check_coverage("P_d", {0.6, 0.8}, 400,
                 [](unsigned long seed) {
                   Rng rng(seed);
                   const auto phi = grid(0.60, 0.80, 0.01);
                   TableBuilder b;
                   b.column("phi", phi);
                   b.noisy("P_star", phi, [](std::size_t, double x) { return th::P_d_star(x, 0.841, 1.682); }, 0.02, rng);
                   return b.t;
                 },
                 {{"phi_max", 0.841}, {"A", 1.682}});
}

TEST(Coverage, PowerLawExponentErrorMatchesScatter) {
  check_coverage("power_law", {0.8, 0.85}, 300,
                 [](unsigned long seed) {
                   Rng rng(seed);
                   const auto phi = grid(0.80, 0.85, 0.0025);
                   TableBuilder b;
                   b.column("phi", phi);
                   b.noisy("P_star", phi, [](std::size_t, double x) { return th::P_J_star(x, 0.8525, 0.07); }, 0.01, rng);
                   return b.t;
                 },
                 {{"phi_c", 0.8525}, {"x", 2.0}});
}
