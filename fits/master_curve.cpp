// Cubic B-spline master curve on GSL's gsl_bspline, with linear continuation.
#include "fits/master_curve.hpp"

#include <gsl/gsl_bspline.h>
#include <gsl/gsl_matrix.h>

#include <cmath>

namespace jamflow::fits {

MasterCurve::MasterCurve(double x0, double s_lo, double s_hi, int n_breaks) : x0_(x0) {
  if (n_breaks < 2) n_breaks = 2;
  if (!(s_hi > s_lo)) s_hi = s_lo + 1e-6;
  for (int i = 0; i < n_breaks; ++i) breaks_.push_back(s_lo + (s_hi - s_lo) * i / (n_breaks - 1));
  w_ = gsl_bspline_alloc(4, breaks_.size());
  gsl_vector_view bv = gsl_vector_view_array(breaks_.data(), breaks_.size());
  gsl_bspline_knots(&bv.vector, w_);
  d_ = gsl_matrix_alloc(gsl_bspline_ncoeffs(w_), 2);
}

MasterCurve::MasterCurve(const MasterCurve& o)
    : MasterCurve(o.x0_, o.breaks_.front(), o.breaks_.back(), static_cast<int>(o.breaks_.size())) {}

MasterCurve::~MasterCurve() {
  gsl_matrix_free(d_);
  gsl_bspline_free(w_);
}

std::size_t MasterCurve::n_coefficients() const { return gsl_bspline_ncoeffs(w_); }
double MasterCurve::s(double x) const { return std::asinh(x / x0_); }
double MasterCurve::ds_dx(double x) const { return 1.0 / std::sqrt(x0_ * x0_ + x * x); }

void MasterCurve::eval_inside(double s, std::vector<double>& B, std::vector<double>& dB) const {
  gsl_bspline_deriv_eval(s, 1, d_, w_);
  const std::size_t n = n_coefficients();
  B.resize(n);
  dB.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    B[k] = gsl_matrix_get(d_, k, 0);
    dB[k] = gsl_matrix_get(d_, k, 1);
  }
}

void MasterCurve::basis(double x, std::vector<double>& B, std::vector<double>* dB) const {
  const double sv = s(x);
  const double lo = breaks_.front(), hi = breaks_.back();
  std::vector<double> d;
  const double at = sv < lo ? lo : (sv > hi ? hi : sv);
  eval_inside(at, B, d);
  if (at != sv)  // linear continuation: B(s) = B(end) + (s − end) B'(end)
    for (std::size_t k = 0; k < B.size(); ++k) B[k] += (sv - at) * d[k];
  if (dB) *dB = std::move(d);
}

double MasterCurve::ln_y(const std::vector<double>& c, double x, double* d_dx) const {
  std::vector<double> B, dB;
  basis(x, B, d_dx ? &dB : nullptr);
  double v = 0, d = 0;
  for (std::size_t k = 0; k < B.size(); ++k) {
    v += c[k] * B[k];
    if (d_dx) d += c[k] * dB[k];
  }
  if (d_dx) *d_dx = d * ds_dx(x);
  return v;
}

}  // namespace jamflow::fits
