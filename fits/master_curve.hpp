#pragma once
// The smooth master curve of the scaling collapse: ln y as a cubic B-spline in
// s = asinh(x/x0), continued linearly (in s) beyond its end breakpoints.
//
// Why s = asinh(x/x0): the scaled curve is smooth through x = 0 (φ = φ_J at finite τ_c*)
// and a power law at large x (P* τ^{4/5} ∝ x^−2 on the OH side), where asinh(x/x0) ≈
// ln(2x/x0), so a power law is a straight line in (s, ln y) — which is also why the spline
// is extrapolated linearly.

#include <gsl/gsl_bspline.h>
#include <gsl/gsl_matrix.h>

#include <vector>

namespace jamflow::fits {

class MasterCurve {
 public:
  /// Cubic B-spline basis on breakpoints uniform in s over [s_lo, s_hi] (n_breaks ≥ 2),
  /// x0 > 0 the scale of x.
  MasterCurve(double x0, double s_lo, double s_hi, int n_breaks);
  MasterCurve(const MasterCurve& other);
  MasterCurve& operator=(const MasterCurve&) = delete;
  ~MasterCurve();

  std::size_t n_coefficients() const;
  double x0() const { return x0_; }
  const std::vector<double>& breakpoints() const { return breaks_; }
  double s(double x) const;
  double ds_dx(double x) const;
  /// Basis values B_k(s(x)) and, when dB is not null, their derivatives dB_k/ds.
  void basis(double x, std::vector<double>& B, std::vector<double>* dB) const;
  /// ln y of the curve with coefficients c, and d ln y / dx when deriv is not null.
  double ln_y(const std::vector<double>& c, double x, double* d_dx = nullptr) const;

 private:
  void eval_inside(double s, std::vector<double>& B, std::vector<double>& dB) const;
  double x0_;
  std::vector<double> breaks_;
  gsl_bspline_workspace* w_ = nullptr;
  gsl_matrix* d_ = nullptr;
};

}  // namespace jamflow::fits
