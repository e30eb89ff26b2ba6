#pragma once
// Theory curves of the paper's section 2 (Otsuki, Hayakawa, Luding 2010), all closed forms.
// Every function takes the area fraction φ and returns a reduced (dimensionless) quantity;
// the equation label of the paper is cited at each one. Constants are the paper's values.

namespace jamflow::fits::theory {

/// φ_P = π/(2√3): the hexagonal close-packing fraction where P*_dense diverges.
inline constexpr double phi_P = 0.90689968211710892;
inline constexpr double c1 = -0.04;    ///< h(x) = 1 + c1 x + c3 x³ (P*_dense)
inline constexpr double c3 = 3.25;
inline constexpr double phi_c = 0.699; ///< centre of the switch M(φ) in P*_Q (eq. P_Q)
inline constexpr double m0 = 0.0111;   ///< width of the switch M(φ)
inline constexpr double c_eta = 0.037; ///< η*_L, η*_K (eq. eta:eq, etaK:eq)
inline constexpr double phi_eta = 0.71;

/// Henderson's pair correlation at contact, g2 = (1 − 7φ/16)/(1 − φ)² (below eq. eq:g4).
double g2(double phi);
/// Improved pair correlation, g4 = g2 − (φ³/16)/(8(1 − φ)⁴) (eq. eq:g4).
double g4(double phi);
/// Enskog reduced pressure of elastic rigid disks, P4* = 2φ g4 (eq. P4:eq).
double P4_star(double phi);
/// Inelastic Enskog reduced pressure (1 + e) φ g4 (→ P4* as e → 1; DESIGN.md §3).
double P4_star_inelastic(double phi, double e);
/// h(x) = 1 + c1 x + c3 x³, the correction factor of P*_dense.
double h(double x);
/// High-density pressure, P*_dense = 2φ_P/(φ_P − φ) h(φ_P − φ) − 1 (below eq. P4:eq).
double P_dense_star(double phi);
/// Switch of the interpolation, M(φ) = [1 + exp(−(φ − φ_c)/m0)]⁻¹ (eq. P_Q).
double M(double phi);
/// Interpolation P*_Q = P4* + M(φ)[P*_dense − P4*] (eq. P_Q).
double P_Q_star(double phi);
/// Enskog–Boltzmann viscosity, η*_E = 1/g2 + 2φ + (1 + 8/π) φ² g2 (eq. etaE:eq).
double eta_E_star(double phi);
/// Luding's empirical viscosity, η*_L = (1 + c_η/(φ_η − φ) − c_η/φ_η) η*_E (eq. eta:eq).
double eta_L_star(double phi);
/// Khain's empirical viscosity, η*_K = (1 + c_η/(φ_η − φ) (φ/φ_η)³) η*_E (eq. etaK:eq).
double eta_K_star(double phi);
/// Scaled temperature T*_K = η*_K/(φ² g2) (eq. TK).
double T_K_star(double phi);
/// Scaled temperature T*_L = η*_L/(φ² g2) (eq. TL).
double T_L_star(double phi);
/// Enskog scaled temperature T*_E = η*_E/(φ² g2) (the divisor of figure T(b)).
double T_E_star(double phi);

/// The "−1" scaling forms near φ_max (eqs. Pd:eq, etad:eq): P_d* = A/(φ_max − φ),
/// η_d* = B/(φ_max − φ); the paper takes A = 2 φ_max.
double P_d_star(double phi, double phi_max, double A);
double eta_d_star(double phi, double phi_max, double B);
/// The "OH" scaling forms below φ_J (eqs. scaling:P, scaling:eta): P_J* = a (φ_J − φ)⁻²,
/// η_J* = b (φ_J − φ)⁻³.
double P_J_star(double phi, double phi_J, double a);
double eta_J_star(double phi, double phi_J, double b);

}  // namespace jamflow::fits::theory
