// Closed forms of the paper's section 2; see theory.hpp for the equation of each.
#include "fits/theory.hpp"

#include <cmath>
#include <numbers>

namespace jamflow::fits::theory {

double g2(double phi) { return (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi)); }

double g4(double phi) {
  const double q = (1.0 - phi) * (1.0 - phi);
  return g2(phi) - (phi * phi * phi / 16.0) / (8.0 * q * q);
}

double P4_star(double phi) { return 2.0 * phi * g4(phi); }

double P4_star_inelastic(double phi, double e) { return (1.0 + e) * phi * g4(phi); }

double h(double x) { return 1.0 + c1 * x + c3 * x * x * x; }

double P_dense_star(double phi) {
  const double d = phi_P - phi;
  return 2.0 * phi_P / d * h(d) - 1.0;
}

double M(double phi) { return 1.0 / (1.0 + std::exp(-(phi - phi_c) / m0)); }

double P_Q_star(double phi) {
  const double p4 = P4_star(phi);
  return p4 + M(phi) * (P_dense_star(phi) - p4);
}

double eta_E_star(double phi) {
  const double g = g2(phi);
  return 1.0 / g + 2.0 * phi + (1.0 + 8.0 / std::numbers::pi) * phi * phi * g;
}

double eta_L_star(double phi) {
  return (1.0 + c_eta / (phi_eta - phi) - c_eta / phi_eta) * eta_E_star(phi);
}

double eta_K_star(double phi) {
  const double r = phi / phi_eta;
  return (1.0 + c_eta / (phi_eta - phi) * r * r * r) * eta_E_star(phi);
}

double T_K_star(double phi) { return eta_K_star(phi) / (phi * phi * g2(phi)); }
double T_L_star(double phi) { return eta_L_star(phi) / (phi * phi * g2(phi)); }
double T_E_star(double phi) { return eta_E_star(phi) / (phi * phi * g2(phi)); }

double P_d_star(double phi, double phi_max, double A) { return A / (phi_max - phi); }
double eta_d_star(double phi, double phi_max, double B) { return B / (phi_max - phi); }
double P_J_star(double phi, double phi_J, double a) {
  const double d = phi_J - phi;
  return a / (d * d);
}
double eta_J_star(double phi, double phi_J, double b) {
  const double d = phi_J - phi;
  return b / (d * d * d);
}

}  // namespace jamflow::fits::theory
