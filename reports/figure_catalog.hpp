#pragma once
// What each figure of the paper shows (DESIGN.md §4): its campaign, its panels, which
// quantity against which, the axes the paper draws logarithmic, and the theory curves.
// The captions of otsuki-hayakawa-luding-2010.tex are the specification.

#include <optional>
#include <string>
#include <vector>

namespace jamflow::reports {

struct PanelSpec {
  std::string id;      ///< "a" | "b"
  std::string y;       ///< quantity: a table column (P_star, eta_star, Z, T_star, tau_E_star, ...)
                       ///< or a ratio "eta_over_E", "T_over_E", "tau_cE_over_Z", or the collapse
                       ///< "P_collapse", "eta_collapse"
  std::string x = "phi";  ///< "phi" | "phiJ_minus_phi" | "collapse_x"
  std::optional<double> phi_lo, phi_hi;  ///< the panel's φ range (caption), inclusive
  bool log_x = false, log_y = false;
  /// Curves drawn: P_Q, P4, P4_inelastic, eta_E, eta_L, eta_K, T_K, T_L, T_E, eta_L/E,
  /// eta_K/E, T_K/E, T_L/E, unity, P_d, eta_d, P_J, eta_J, tau_omega_0.01.
  std::vector<std::string> curves;
  std::string xlabel, ylabel;
};

enum class FigureKind { series, profile_snapshot, phase };

struct FigureSpec {
  std::string label;     ///< the paper's \label, e.g. "fig:Z"
  std::string stem;      ///< file and campaign stem: label with ':' as '_' ("fig_Z")
  FigureKind kind = FigureKind::series;
  std::string group_by;  ///< series per "tau_c", "e" or "e,tau_c"
  std::vector<PanelSpec> panels;
  std::string paper_shows;  ///< what the paper's figure shows (from caption and text)
  /// The figure whose fits this one draws (the log and collapse plots reuse the φ plots').
  std::string fits_from;
  /// Said at every scale but paper: why the reduced campaign cannot resolve the physics.
  std::string reduced_note;
  double e_fixed = 0;    ///< the figure's single e, when it has one (0 otherwise)
};

/// The twenty figures, in the paper's order.
const std::vector<FigureSpec>& figure_catalog();
const FigureSpec* find_figure(const std::string& stem);

}  // namespace jamflow::reports
