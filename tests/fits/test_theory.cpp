// Theory curves of section 2 against values worked out by hand from the paper's formulas.
// The arithmetic is written next to each number; tolerances are relative 1e-9 because the
// hand values carry 10–12 significant digits.
#include <gtest/gtest.h>

#include <cmath>

#include "fits/theory.hpp"

namespace th = jamflow::fits::theory;

namespace {
void expect_rel(double got, double want, double rel = 1e-9) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << "got " << got << ", want " << want;
}
}  // namespace

TEST(Theory, PairCorrelationsAtHalf) {
  // g2(0.5) = (1 − 7·0.5/16)/(1 − 0.5)² = 0.78125/0.25 = 3.125
  expect_rel(th::g2(0.5), 3.125);
  // g4(0.5) = 3.125 − (0.125/16)/(8·0.5⁴) = 3.125 − 0.0078125/0.5 = 3.109375  (eq. eq:g4)
  expect_rel(th::g4(0.5), 3.109375);
  // P4*(0.5) = 2·0.5·3.109375 = 3.109375  (eq. P4:eq)
  expect_rel(th::P4_star(0.5), 3.109375);
}

TEST(Theory, PairCorrelationsAtPointSeven) {
  // g2(0.7) = (1 − 0.30625)/0.09 = 0.69375/0.09 = 7.708333333
  expect_rel(th::g2(0.7), 7.708333333333, 1e-11);
  // g4(0.7) = 7.708333333 − (0.343/16)/(8·0.3⁴) = 7.708333333 − 0.0214375/0.0648
  //         = 7.708333333 − 0.330825617 = 7.377507716
  expect_rel(th::g4(0.7), 7.377507716);
  // P4*(0.7) = 1.4·7.377507716 = 10.32851080
  expect_rel(th::P4_star(0.7), 10.32851080);
  // Inelastic Enskog (1+e)φ g4: e = 0.9 at 0.7: 1.9·0.7·7.377507716 = 9.812085262; e → 1 is P4*.
  expect_rel(th::P4_star_inelastic(0.7, 0.9), 9.812085262);
  expect_rel(th::P4_star_inelastic(0.7, 1.0), th::P4_star(0.7), 1e-15);
}

TEST(Theory, DensePressureAndInterpolation) {
  // φ_P = π/(2√3) = 0.9068996821
  expect_rel(th::phi_P, 0.9068996821, 1e-10);
  // P*_dense(0.7): d = 0.2068996821, h(d) = 1 − 0.04·d + 3.25·d³ = 1 − 0.0082759873 + 0.0287848...
  //   = 1.0205088..., 2φ_P/d = 8.7665..., P*_dense = 8.7665·1.02051 − 1 = 7.946355888
  expect_rel(th::P_dense_star(0.7), 7.946355888, 1e-9);
  // M(0.7) = 1/(1 + exp(−0.001/0.0111)) = 1/(1 + exp(−0.0900900901)) = 1/1.9138530 = 0.5225073017
  expect_rel(th::M(0.7), 0.5225073017);
  // P*_Q(0.7) = 10.32851080 + 0.5225073017·(7.946355888 − 10.32851080) = 9.083817466  (eq. P_Q)
  expect_rel(th::P_Q_star(0.7), 9.083817466);
  // At 0.3, M = 1/(1 + exp(36.04)) ≈ 2.4e-16: P*_Q is P4*(0.3) = 0.6·g4(0.3).
  // g2(0.3) = 0.86875/0.49 = 1.772959184; g4 = 1.772959184 − (0.027/16)/(8·0.2401)
  //   = 1.772959184 − 0.000878540 = 1.772080643; P4* = 0.6·1.772080643 = 1.063248386
  expect_rel(th::P_Q_star(0.3), 1.063248386);
  expect_rel(th::M(0.3), 2.448352971e-16, 1e-6);
}

TEST(Theory, ViscositiesAtHalf) {
  // η*_E(0.5) = 1/3.125 + 2·0.5 + (1 + 8/π)·0.25·3.125
  //           = 0.32 + 1 + 3.546479089·0.78125 = 1.32 + 2.770686789 = 4.090686789  (eq. etaE:eq)
  expect_rel(th::eta_E_star(0.5), 4.090686789);
  // η*_L(0.5) = (1 + 0.037/0.21 − 0.037/0.71)·4.090686789
  //           = (1 + 0.1761904762 − 0.0521126761)·4.090686789 = 1.124077800·4.090686789
  //           = 4.598250206  (eq. eta:eq)
  expect_rel(th::eta_L_star(0.5), 4.598250206);
  // η*_K(0.5) = (1 + 0.037/0.21·(0.5/0.71)³)·4.090686789 = (1 + 0.1761904762·0.3492502)·4.090687
  //           = 1.061534575·4.090686789 = 4.342404413  (eq. etaK:eq)
  expect_rel(th::eta_K_star(0.5), 4.342404413);
}

TEST(Theory, TemperaturesAtHalf) {
  // φ² g2 = 0.25·3.125 = 0.78125
  expect_rel(th::T_K_star(0.5), 4.342404413 / 0.78125);  // = 5.558277649  (eq. TK)
  expect_rel(th::T_K_star(0.5), 5.558277649);
  expect_rel(th::T_L_star(0.5), 5.885760264);            // 4.598250206/0.78125  (eq. TL)
  expect_rel(th::T_E_star(0.5), 5.236079089);            // 4.090686789/0.78125
}

TEST(Theory, ScalingForms) {
  // P_d* = 2·0.841/(0.841 − 0.8) = 1.682/0.041 = 41.02439024  (eq. Pd:eq)
  expect_rel(th::P_d_star(0.8, 0.841, 2 * 0.841), 41.02439024);
  // η_d* = 7/(0.041) = 170.7317073  (eq. etad:eq)
  expect_rel(th::eta_d_star(0.8, 0.841, 7.0), 170.7317073);
  // P_J* = 0.07/0.0525² = 0.07/0.00275625 = 25.39682540  (eq. scaling:P)
  expect_rel(th::P_J_star(0.8, 0.8525, 0.07), 25.39682540);
  // η_J* = 0.002/0.0525³ = 0.002/0.000144703125 = 13.82140158  (eq. scaling:eta)
  expect_rel(th::eta_J_star(0.8, 0.8525, 0.002), 13.82140158);
}
