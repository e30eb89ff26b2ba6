#pragma once
// Figure `phase`: the paper's schematic (φ, e) diagram made from measurements. For each e of
// the P_eta_poly_e* figures: the crossover φ_×(e) between the "−1" and "OH" regimes (fits'
// crossover model), φ_max(e) and φ_J(e) (fits of P_d+eta_d, P_J+eta_J), and the φ where the
// measured τ_ω*(φ) crosses 0.01, the criterion of section 3.4 and the conclusion. All at the
// stiffest τ_c* of the scale, the rigid-limit proxy. The e axis is drawn as 1 − e (log).

#include <optional>
#include <string>
#include <vector>

#include "fits/fits.hpp"
#include "reports/figure_table.hpp"
#include "reports/fit_plan.hpp"

namespace jamflow::reports {

struct PhaseRow {
  double e;
  std::optional<std::pair<double, double>> phi_cross, phi_max, phi_J;  ///< value, err
  std::optional<double> phi_tau_omega;  ///< where τ_ω* = 0.01 (interpolated in log τ_ω*)
  std::string tau_omega_note;           ///< when there is no crossing on the grid
};

/// φ where log τ_ω*(φ) crosses log 0.01 between neighbouring grid points of one e
/// (linear interpolation), from rows of `table` with that e; nullopt + note if none.
std::optional<double> tau_omega_crossing(const fits::Table& table, double e, std::string& note);

/// One row per e that has a P_eta_poly_e<e> figure fit or τ_ω* data in `tau_table`.
std::vector<PhaseRow> phase_rows(const std::vector<FitRecord>& fits, const fits::Table& tau_table);

FigureTable build_phase_figure(const std::vector<PhaseRow>& rows);

}  // namespace jamflow::reports
