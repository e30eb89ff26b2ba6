// The energy of the time-averaged flow about the imposed profile, as a fraction of T
// (`mean_flow_energy_ratio`): T of eq. S:calc counts a bent mean flow's kinetic energy, and this
// observable measures how much of T that is.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/engine.hpp"
#include "sim/sampler.hpp"

using namespace jamflow::sim;

namespace {

constexpr int kParticles = 1000;  // 50 per bin of y
constexpr double kL = 40, kGammaDot = 0.01;

/// Disks on a line of y, equally spaced (the x coordinates only spread them), moving with the
/// imposed flow γ̇ y plus a bent part A sin(2π y/L) in x and ±c in y.
State flow_state(double bend, double c) {
  State s;
  s.resize(kParticles);
  s.L = kL;
  s.gamma_dot = kGammaDot;
  std::vector<double> xs(kParticles), ys(kParticles);
  for (int k = 0; k < kParticles; ++k) {
    ys[k] = -kL / 2 + (k + 0.5) * kL / kParticles;
    xs[k] = std::fmod(7.3 * k, kL);
    s.diameter[k] = 1;
  }
  s.set_positions(xs, ys);
  for (int k = 0; k < kParticles; ++k) {
    s.vx[k] = kGammaDot * ys[k] + bend * std::sin(2 * std::numbers::pi * ys[k] / kL);
    s.vy[k] = k % 2 ? c : -c;
  }
  return s;
}

/// The summary's observables of the samples taken (the box and shear rate of flow_state).
nlohmann::json observables_of(const Sampler& sampler) {
  Parameters p;
  p.N = kParticles;
  Derived d{};
  d.gamma_dot = kGammaDot;
  return sampler.observables(p, d, kL * kL);
}

nlohmann::json observables_of(const State& s, const MeasureFlags& flags, int samples) {
  Sampler sampler(flags);
  for (int k = 0; k < samples; ++k) sampler.sample(s, PairSums{}, 1.0);
  return observables_of(sampler);
}

/// A bin's mean of sin(2π y/L) over its 50 equally spaced disks is sin(2π y_b/L) times this.
const double kBinSinc = std::sin(std::numbers::pi / 20) / (50 * std::sin(std::numbers::pi / kParticles));

const MeasureFlags kTemperatureAndProfile{false, true, false, false, true, false};

}  // namespace

TEST(MeanFlow, BentFlowEnergyIsItsShareOfTheTemperature) {
  // Bin b holds 50 equally spaced disks, so its mean of sin(2π y/L) is sin(2π y_b/L) D with
  // D = sin(π/20) / (50 sin(π/1000)); over the 20 bin centres the mean of sin² is 1/2, over the
  // 1000 disks too. So E = A² D²/4 and T = (A²/2 + c²)/2 (eq. S:calc, peculiar momenta about γ̇ y).
  const double A = 0.03, c = 0.02, D = kBinSinc;
  const nlohmann::json j = observables_of(flow_state(A, c), kTemperatureAndProfile, 8);
  ASSERT_TRUE(j.contains("mean_flow_energy_ratio"));
  EXPECT_NEAR(j["T"]["mean"].get<double>(), (A * A / 2 + c * c) / 2, 1e-15);
  EXPECT_NEAR(j["mean_flow_energy_ratio"]["mean"].get<double>(), A * A * D * D / (A * A + 2 * c * c), 1e-12);
  EXPECT_NEAR(j["mean_flow_energy_ratio"]["err"].get<double>(), 0.0, 1e-12);  // identical samples
}

TEST(MeanFlow, StraightFlowHasNone) {
  // Thermal motion about a straight profile: no mean-flow energy, however hot.
  const nlohmann::json j = observables_of(flow_state(0, 0.05), kTemperatureAndProfile, 8);
  EXPECT_NEAR(j["mean_flow_energy_ratio"]["mean"].get<double>(), 0.0, 1e-14);
}

TEST(MeanFlow, BinNoiseIsTakenOut) {
  // Two samples whose bent parts have opposite signs: the time-averaged flow is straight, and
  // each bin's mean has the error of two values ±a_b, δu_b = a_b = A D |sin(2π y_b/L)|. The
  // estimate subtracts δu_b² from the squared deviation of the bin means (what noise adds to it
  // on average), so here, with no deviation left, E = −½ Σ_b w_b δu_b² = −A² D²/4 exactly: the
  // estimate is unbiased, and without a bent flow it scatters about 0, below it too.
  const double A = 0.03;
  Sampler sampler(kTemperatureAndProfile);
  sampler.sample(flow_state(A, 0.02), PairSums{}, 1.0);
  sampler.sample(flow_state(-A, 0.02), PairSums{}, 1.0);
  const nlohmann::json j = observables_of(sampler);
  const double T = j["T"]["mean"].get<double>(), D = kBinSinc;
  const double expected = -A * A * D * D / 4 / T;
  EXPECT_NEAR(j["mean_flow_energy_ratio"]["mean"].get<double>(), expected, 1e-12 * std::abs(expected));
}

TEST(MeanFlow, OnlyWithProfileAndTemperature) {
  const State s = flow_state(0.03, 0.02);
  EXPECT_FALSE(observables_of(s, MeasureFlags{true, true, false, false, false, false}, 4).contains("mean_flow_energy_ratio"));
  EXPECT_FALSE(observables_of(s, MeasureFlags{false, false, false, false, true, false}, 4).contains("mean_flow_energy_ratio"));
  // Disks moving exactly with the imposed flow: T = 0, no share of it to give (not inf or NaN).
  const nlohmann::json still = observables_of(flow_state(0, 0), kTemperatureAndProfile, 4);
  EXPECT_EQ(still["T"]["mean"].get<double>(), 0.0);
  EXPECT_FALSE(still.contains("mean_flow_energy_ratio"));
}
