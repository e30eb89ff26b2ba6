#pragma once
// The values the paper reports for the bidisperse system (DESIGN.md §3: fitted or chosen by
// eye in the captions of P_eta_poly_wide ... P_eta_poly_log_e0.998), and the theory's
// exponents: what our fits are compared with.

#include <optional>

namespace jamflow::reports {

struct PaperValues {
  double e;
  double phi_max, B, phi_J, a, b;
  double A() const { return 2 * phi_max; }  ///< the paper's choice A = 2 φ_max
};

/// The paper's row for restitution e (0.1, 0.9, 0.99, 0.998), nullopt for any other e.
inline std::optional<PaperValues> paper_values(double e) {
  constexpr PaperValues rows[] = {{0.1, 0.841, 7.0, 0.8525, 0.07, 0.002},
                                  {0.9, 0.841, 7.0, 0.8525, 0.07, 0.002},
                                  {0.99, 0.848, 10.0, 0.8525, 0.035, 0.0015},
                                  {0.998, 0.851, 25.0, 0.8525, 0.01, 0.001}};
  for (const auto& r : rows)
    if (r.e > e - 1e-9 && r.e < e + 1e-9) return r;
  return std::nullopt;
}

inline constexpr double kPaperPhiJ = 0.8525;
/// Plateau exponents of P* and η* against τ_c* near φ_J (section 3.3): 4/5 and 6/5; the
/// collapse abscissa exponent 2/5.
inline constexpr double kPlateauExponentP = 0.8;
inline constexpr double kPlateauExponentEta = 1.2;
inline constexpr double kCollapseXExponent = 0.4;

}  // namespace jamflow::reports
