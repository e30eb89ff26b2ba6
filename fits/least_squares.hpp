#pragma once
// Weighted nonlinear least squares on GSL's gsl_multifit_nlinear (trust-region
// Levenberg–Marquardt), the one solver every model of fits/ goes through.
//
// A Problem is written in the natural parameters the user sees (φ_J, a, ...). Parameters
// with a lower bound are solved for internally as p = lower + exp(u), so a critical density
// can never fall at or below the densities of the data; fixed parameters are left out of
// the solver. The covariance is computed afterwards from the Jacobian in the natural
// parameters, so errors are those of the reported values (not of u).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace jamflow::fits {

struct Problem {
  std::vector<std::string> names;             ///< natural parameter names
  std::vector<double> start;                  ///< starting (or fixed) values
  std::vector<std::optional<double>> lower;   ///< p > lower, via p = lower + exp(u)
  std::vector<bool> fixed;                    ///< held at `start`
  std::size_t n_residuals = 0;
  /// Weighted residuals r_i = (model_i − y_i)/σ_i at natural parameters p; when J is not
  /// null also the analytic Jacobian ∂r_i/∂p_k, row-major n_residuals × names.size().
  std::function<void(const std::vector<double>& p, std::vector<double>& r,
                     std::vector<double>* J)>
      eval;
};

struct SolveOptions {
  std::size_t max_iterations = 500;
  double xtol = 1e-10;
  double gtol = 1e-10;
};

struct Solution {
  std::vector<double> value;  ///< natural parameters at the minimum
  std::vector<double> err;    ///< sqrt of the covariance diagonal (0 when fixed), NOT scaled
  std::vector<double> cov;    ///< covariance, row-major p × p, NOT scaled (zero rows when fixed)
  double chi2 = 0;
  int dof = 0;
  int iterations = 0;
  double chi2_dof() const { return chi2 / dof; }
};

/// Minimises Σ r_i². Throws FitError for too few points (n ≤ free parameters), no
/// convergence within max_iterations, or a singular Jacobian at the minimum (naming the
/// parameter that is not determined).
Solution solve(const Problem& problem, const SolveOptions& options = {});

/// p-value of χ² with dof degrees of freedom (probability of a larger χ²).
double chi2_p_value(double chi2, int dof);

/// Whether reported errors are scaled by sqrt(χ²/dof), and why. Scaled when the data carry
/// no error bars (unit weights), or when χ² is improbably large for dof (p < 0.01: the
/// error bars under-state the scatter); never scaled down.
struct ErrorScaling {
  bool scaled = false;
  double factor = 1;
  std::string reason;
};
ErrorScaling decide_error_scaling(double chi2, int dof, bool errors_given);

}  // namespace jamflow::fits
