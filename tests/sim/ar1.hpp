#pragma once
// AR(1) series of known integrated autocorrelation time for the error-bar tests:
// x_t = a x_{t−1} + ε_t, τ_int = (1 + a) / (2 (1 − a)), stationary variance 1 / (1 − a²).

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <vector>

namespace jamflow::sim::testing {

inline double a_for_tau(double tau_int) { return (2 * tau_int - 1) / (2 * tau_int + 1); }

/// The exact error of the mean of n stationary samples, σ² (n + 2 Σ_t (n − t) a^t) / n².
inline double exact_error(double a, int n) {
  double sum = n, at = 1;
  for (int t = 1; t < n; ++t) sum += 2.0 * (n - t) * (at *= a);
  return std::sqrt(sum / (1 - a * a)) / n;
}

struct Ar1 {
  gsl_rng* rng;
  double a = 0, v = 0;
  explicit Ar1(unsigned long seed) : rng(gsl_rng_alloc(gsl_rng_mt19937)) { gsl_rng_set(rng, seed); }
  ~Ar1() { gsl_rng_free(rng); }
  Ar1(const Ar1&) = delete;
  Ar1& operator=(const Ar1&) = delete;
  /// Starts a new stationary realisation with coefficient a.
  void start(double coefficient) {
    a = coefficient;
    v = gsl_ran_gaussian(rng, 1 / std::sqrt(1 - a * a));
  }
  double next() { return v = a * v + gsl_ran_gaussian(rng, 1.0); }
  std::vector<double> series(double coefficient, int n) {
    start(coefficient);
    std::vector<double> x(n);
    for (double& xt : x) xt = next();
    return x;
  }
};

}  // namespace jamflow::sim::testing
