// Every failure path gives its error, never a number: FitError for a fit that cannot be done
// (too few points, singular Jacobian, no convergence, no acceptable window), FitInputError for
// bad input (column, model, window, fixed parameter, cell).
#include <gtest/gtest.h>

#include <cmath>

#include "fits/fits.hpp"
#include "fits/least_squares.hpp"
#include "fits/theory.hpp"
#include "synthetic.hpp"

using namespace jamflow::fits;
using namespace jamflow::fits::testing;
namespace th = jamflow::fits::theory;

namespace {

Table oh_table() {
  Rng rng(51);
  const auto phi = grid(0.80, 0.85, 0.0025);
  TableBuilder b;
  b.column("phi", phi);
  b.noisy("P_star", phi, [](std::size_t, double x) { return th::P_J_star(x, 0.8525, 0.07); }, 0.03, rng);
  return b.t;
}

FitRequest req(const std::string& model) {
  FitRequest r;
  r.model = model;
  return r;
}

// Expects `f` to throw exactly a FitError (not the input subclass) whose message has `part`.
template <class F>
void expect_fit_error(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << part << "'";
  } catch (const FitInputError& e) {
    ADD_FAILURE() << "input error instead of a fit error: " << e.what();
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

template <class F>
void expect_input_error(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << part << "'";
  } catch (const FitInputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Failures, TooFewPoints) {
  FitRequest r = req("P_J");
  r.window = {0.8475, 0.85};  // two points for two parameters
  expect_fit_error([&] { fit(oh_table(), r); }, "too few points");
}

TEST(Failures, EmptyWindow) {
  FitRequest r = req("P_J");
  r.window = {0.1, 0.2};
  expect_fit_error([&] { fit(oh_table(), r); }, "too few points");
}

TEST(Failures, SingularJacobian) {
  // y = (p0 + p1) x: only the sum is determined.
  Problem p;
  p.names = {"p0", "p1"};
  p.start = {1, 1};
  p.lower = {std::nullopt, std::nullopt};
  p.fixed = {false, false};
  p.n_residuals = 5;
  p.eval = [](const std::vector<double>& q, std::vector<double>& r, std::vector<double>* J) {
    r.resize(5);
    if (J) J->resize(10);
    for (int i = 0; i < 5; ++i) {
      r[i] = (q[0] + q[1]) * i - 3.0 * i;
      if (J) (*J)[2 * i] = (*J)[2 * i + 1] = i;
    }
  };
  expect_fit_error([&] { solve(p); }, "singular Jacobian");
}

TEST(Failures, SingularJacobianFromTheData) {
  // All points at one density: φ_max and A cannot be told apart.
  TableBuilder b;
  b.column("phi", {0.8, 0.8, 0.8, 0.8, 0.8});
  b.column("P_star", {41, 40, 42, 41.5, 40.5});
  b.column("P_star_err", {1, 1, 1, 1, 1});
  FitRequest r = req("P_d");
  r.window = {0.7, 0.9};
  try {
    fit(b.t, r);
    ADD_FAILURE() << "a number from degenerate data";
  } catch (const FitInputError& e) {
    ADD_FAILURE() << e.what();
  } catch (const FitError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(m.find("singular") != std::string::npos || m.find("converge") != std::string::npos) << m;
  }
}

TEST(Failures, NonConvergence) {
  // Rosenbrock in least-squares form (plus a third residual, zero at the same minimum, so
  // that there are more residuals than parameters) from far away, allowed two iterations.
  Problem p;
  p.names = {"u", "v"};
  p.start = {-1.2, 1.0};
  p.lower = {std::nullopt, std::nullopt};
  p.fixed = {false, false};
  p.n_residuals = 3;
  p.eval = [](const std::vector<double>& q, std::vector<double>& r, std::vector<double>* J) {
    r = {10 * (q[1] - q[0] * q[0]), 1 - q[0], 0.1 * (q[0] + q[1] - 2)};
    if (J) *J = {-20 * q[0], 10, -1, 0, 0.1, 0.1};
  };
  SolveOptions o;
  o.max_iterations = 2;
  expect_fit_error([&] { solve(p, o); }, "did not converge");
  // With enough iterations the same problem converges to (1, 1).
  const auto s = solve(p);
  EXPECT_NEAR(s.value[0], 1.0, 1e-8);
  EXPECT_NEAR(s.value[1], 1.0, 1e-8);
}

TEST(Failures, NoAcceptableAutomaticWindow) {
  // A −1 law cannot describe points scattered by ±50% with 1% error bars anywhere.
  Rng rng(52);
  const auto phi = grid(0.60, 0.80, 0.01);
  std::vector<double> y, e;
  for (double x : phi) {
    const double t = th::P_d_star(x, 0.841, 1.682);
    y.push_back(t * (1 + 0.5 * rng.normal()));
    e.push_back(0.01 * t);
  }
  TableBuilder b;
  b.column("phi", phi);
  b.column("P_star", y);
  b.column("P_star_err", e);
  expect_fit_error([&] { fit(b.t, req("P_d")); }, "no automatic window");
}

TEST(Failures, BadModel) { expect_input_error([&] { fit(oh_table(), req("P_X")); }, "unknown model 'P_X'"); }

TEST(Failures, BadColumn) {
  FitRequest r = req("P_J");
  r.y = "pressure_star";
  expect_input_error([&] { fit(oh_table(), r); }, "'pressure_star'");
  r = req("P_J");
  r.x = "density";
  expect_input_error([&] { fit(oh_table(), r); }, "'density'");
  r = req("P_J");
  r.err = "sigma";
  expect_input_error([&] { fit(oh_table(), r); }, "'sigma'");
}

TEST(Failures, BadWindow) {
  FitRequest r = req("P_J");
  r.window = {0.85, 0.8};
  expect_input_error([&] { fit(oh_table(), r); }, "--window");
}

TEST(Failures, BadFix) {
  FitRequest r = req("P_J");
  r.fixed["phi_max"] = 0.84;  // P_J has phi_J, not phi_max
  expect_input_error([&] { fit(oh_table(), r); }, "--fix phi_max");
  r = req("P_J");
  r.fixed["phi_J"] = 0.84;  // below the data: the law would diverge inside them
  expect_input_error([&] { fit(oh_table(), r); }, "above the largest density");
}

TEST(Failures, BadCells) {
  Table t = oh_table();
  t.rows[3][1] = "n/a";
  expect_input_error([&] { fit(t, req("P_J")); }, "row 4");
  t = oh_table();
  t.rows[2][2] = "0";
  expect_input_error([&] { fit(t, req("P_J")); }, "not positive");
}

TEST(Failures, CollapseNeedsAKnownExponent) {
  FitRequest r = req("collapse");
  r.y = "Z";
  TableBuilder b;
  b.column("phi", {0.8, 0.81});
  b.column("tau_c", {1e-4, 1e-5});
  b.column("Z", {3, 3.5});
  expect_input_error([&] { fit(b.t, r); }, "y_exponent");
}

TEST(Failures, CrossoverTooFewPoints) {
  TableBuilder b;
  b.column("phi", {0.8, 0.81, 0.82, 0.83});
  b.column("P_star", {40, 50, 60, 80});
  b.column("P_star_err", {1, 1, 1, 1});
  expect_fit_error([&] { fit(b.t, req("crossover")); }, "too few points");
}

TEST(Failures, SeveralTauCInOneCurveAreRefusedUnlessTheCurveRunsAlongTauC) {
  // P* at five τ_c* and one φ: as a function of φ these are five curves (refused); as a
  // function of −τ_c* (the plateau P* = c (0 − (−τ_c*))^−x) one curve, which must fit and
  // recover the exponent 4/5 the data were made with (2% noise: within 3 standard errors).
  const std::vector<double> tau = {1.11e-3, 6.24e-4, 3.51e-4, 1.97e-4, 1.11e-4};
  std::vector<double> minus_tau, p, perr, phi;
  Rng rng(53);
  for (double t : tau) {
    const double truth = 0.5 * std::pow(t, -0.8);
    minus_tau.push_back(-t);
    p.push_back(truth * (1 + 0.02 * rng.normal()));
    perr.push_back(0.02 * truth);
    phi.push_back(0.85);
  }
  TableBuilder b;
  b.column("phi", phi);
  b.column("tau_c", tau);
  b.column("minus_tau_c", minus_tau);
  b.column("P_star", p);
  b.column("P_star_err", perr);
  expect_input_error([&] { fit(b.t, req("power_law")); }, "values of 'tau_c' in one curve");

  FitRequest along = req("power_law");
  along.x = "minus_tau_c";
  along.tau_col = "minus_tau_c";
  along.fixed["phi_c"] = 0;
  along.window = std::make_pair(-1.0, 0.0);
  const nlohmann::json j = fit(b.t, along);
  EXPECT_NEAR(j["x"]["value"].get<double>(), 0.8, 3 * j["x"]["err"].get<double>());
}
