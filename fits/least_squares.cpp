// gsl_multifit_nlinear driver, reparametrisation of bounded parameters, covariance.
#include "fits/least_squares.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>

#include "fits/fits.hpp"

namespace jamflow::fits {
namespace {

struct Context {
  const Problem* problem;
  std::vector<std::size_t> free;  // indices of free natural parameters
  std::vector<double> p, r, J;    // scratch
};

// Internal coordinate x_k of free parameter i: u = ln(p − lower) when bounded, else p.
void to_natural(const Context& c, const gsl_vector* x, std::vector<double>& p) {
  p = c.problem->start;
  for (std::size_t k = 0; k < c.free.size(); ++k) {
    const std::size_t i = c.free[k];
    const double xk = gsl_vector_get(x, k);
    const auto& lo = c.problem->lower[i];
    p[i] = lo ? *lo + std::exp(xk) : xk;
  }
}

// Steps into overflow are given a huge finite cost so the trust region rejects them.
double finite_or_huge(double v) { return std::isfinite(v) ? v : 1e150; }

int eval_f(const gsl_vector* x, void* data, gsl_vector* f) {
  auto& c = *static_cast<Context*>(data);
  to_natural(c, x, c.p);
  c.problem->eval(c.p, c.r, nullptr);
  for (std::size_t i = 0; i < c.problem->n_residuals; ++i)
    gsl_vector_set(f, i, finite_or_huge(c.r[i]));
  return GSL_SUCCESS;
}

int eval_df(const gsl_vector* x, void* data, gsl_matrix* Jout) {
  auto& c = *static_cast<Context*>(data);
  to_natural(c, x, c.p);
  c.problem->eval(c.p, c.r, &c.J);
  const std::size_t np = c.problem->names.size();
  for (std::size_t k = 0; k < c.free.size(); ++k) {
    const std::size_t i = c.free[k];
    // Chain rule for p = lower + exp(u): ∂r/∂u = ∂r/∂p · (p − lower).
    const auto& lo = c.problem->lower[i];
    const double chain = lo ? c.p[i] - *lo : 1.0;
    for (std::size_t n = 0; n < c.problem->n_residuals; ++n)
      gsl_matrix_set(Jout, n, k, finite_or_huge(c.J[n * np + i] * chain));
  }
  return GSL_SUCCESS;
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};

}  // namespace

Solution solve(const Problem& problem, const SolveOptions& options) {
  gsl_set_error_handler_off();  // GSL errors become return codes, never abort()
  Context c{&problem, {}, {}, {}, {}};
  const std::size_t np = problem.names.size();
  for (std::size_t i = 0; i < np; ++i)
    if (!problem.fixed[i]) c.free.push_back(i);
  const std::size_t nf = c.free.size();
  const std::size_t n = problem.n_residuals;
  if (n <= nf)
    throw FitError(fmt::format("too few points: {} for {} free parameters (need at least {})", n,
                               nf, nf + 1));

  Solution s;
  s.value = problem.start;
  s.err.assign(np, 0.0);
  s.cov.assign(np * np, 0.0);
  s.dof = static_cast<int>(n - nf);
  if (nf > 0) {
    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = eval_f;
    fdf.df = eval_df;
    fdf.fvv = nullptr;
    fdf.n = n;
    fdf.p = nf;
    fdf.params = &c;
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    params.trs = gsl_multifit_nlinear_trs_lm;
    std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, nf));
    std::unique_ptr<gsl_vector, VectorDeleter> x0(gsl_vector_alloc(nf));
    for (std::size_t k = 0; k < nf; ++k) {
      const std::size_t i = c.free[k];
      const auto& lo = problem.lower[i];
      double v = problem.start[i];
      // A start on or below its bound is moved just inside it.
      if (lo) v = std::log(std::max(v - *lo, 1e-12));
      gsl_vector_set(x0.get(), k, v);
    }
    gsl_multifit_nlinear_init(x0.get(), &fdf, w.get());
    int info = 0;
    const int status = gsl_multifit_nlinear_driver(options.max_iterations, options.xtol,
                                                   options.gtol, 0.0, nullptr, nullptr, &info,
                                                   w.get());
    s.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
    if (status == GSL_EMAXITER)
      throw FitError(fmt::format("fit did not converge in {} iterations", options.max_iterations));
    if (status != GSL_SUCCESS && status != GSL_ENOPROG)
      throw FitError(fmt::format("fit did not converge: {}", gsl_strerror(status)));
    to_natural(c, gsl_multifit_nlinear_position(w.get()), s.value);
  }

  // χ² and the natural-parameter Jacobian at the minimum.
  std::vector<double> r, J;
  problem.eval(s.value, r, &J);
  s.chi2 = 0;
  for (double v : r) s.chi2 += v * v;
  if (!std::isfinite(s.chi2)) throw FitError("fit did not converge: non-finite residuals");
  if (nf == 0) return s;
  Eigen::MatrixXd Jf(n, nf);
  for (std::size_t row = 0; row < n; ++row)
    for (std::size_t k = 0; k < nf; ++k) Jf(row, k) = J[row * np + c.free[k]];
  // Column scaling first, so the rank test measures degeneracy, not units.
  Eigen::VectorXd scale = Jf.colwise().norm().transpose();
  for (std::size_t k = 0; k < nf; ++k) {
    if (!(scale(k) > 0) || !std::isfinite(scale(k)))
      throw FitError(fmt::format("singular Jacobian: the data do not depend on '{}'",
                                 problem.names[c.free[k]]));
    Jf.col(k) /= scale(k);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jf, Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (sv(nf - 1) < 1e-9 * sv(0)) {
    const Eigen::VectorXd null = svd.matrixV().col(nf - 1);
    std::vector<std::string> involved;
    for (std::size_t k = 0; k < nf; ++k)
      if (std::abs(null(k)) > 0.3) involved.push_back(problem.names[c.free[k]]);
    throw FitError(fmt::format("singular Jacobian: the data do not determine {} separately",
                               fmt::join(involved, " and ")));
  }
  const Eigen::MatrixXd V = svd.matrixV();
  Eigen::MatrixXd cov = V * sv.cwiseInverse().cwiseAbs2().asDiagonal() * V.transpose();
  for (std::size_t a = 0; a < nf; ++a)
    for (std::size_t b = 0; b < nf; ++b)
      s.cov[c.free[a] * np + c.free[b]] = cov(a, b) / (scale(a) * scale(b));
  for (std::size_t i = 0; i < np; ++i) s.err[i] = std::sqrt(s.cov[i * np + i]);

  // ENOPROG means no step could lower the cost: a minimum only if the gradient vanishes.
  Eigen::VectorXd rv = Eigen::Map<const Eigen::VectorXd>(r.data(), n);
  const double grad = (Jf.transpose() * rv).cwiseAbs().maxCoeff();
  if (grad > 1e-4 * std::max(1.0, std::sqrt(s.chi2)))
    throw FitError(fmt::format("fit did not converge: gradient {:.3g} at the last point", grad));
  return s;
}

double chi2_p_value(double chi2, int dof) {
  return dof > 0 ? gsl_cdf_chisq_Q(chi2, static_cast<double>(dof)) : 0.0;
}

ErrorScaling decide_error_scaling(double chi2, int dof, bool errors_given) {
  ErrorScaling e;
  const double chi2_dof = chi2 / dof;
  if (!errors_given) {
    e.scaled = true;
    e.factor = std::sqrt(chi2_dof);
    e.reason = "no error column: unit weights, errors from the scatter (scaled by sqrt(chi2/dof))";
    return e;
  }
  const double p = chi2_p_value(chi2, dof);
  if (p < 0.01 && chi2_dof > 1) {
    e.scaled = true;
    e.factor = std::sqrt(chi2_dof);
    e.reason = fmt::format(
        "chi2/dof = {:.3g} with p = {:.2g} < 0.01: the error bars under-state the scatter, "
        "errors scaled by sqrt(chi2/dof) = {:.3g}",
        chi2_dof, p, e.factor);
  } else {
    e.reason = fmt::format("chi2/dof = {:.3g} (p = {:.2g}) is consistent with the error bars: "
                           "errors not scaled",
                           chi2_dof, p);
  }
  return e;
}

}  // namespace jamflow::fits
