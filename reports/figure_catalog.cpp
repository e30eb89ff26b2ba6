#include "reports/figure_catalog.hpp"

#include <fmt/core.h>

namespace jamflow::reports {
namespace {

const char* kPhi = "phi";

PanelSpec panel(std::string id, std::string y, std::vector<std::string> curves, bool log_y,
                std::string ylabel) {
  PanelSpec p;
  p.id = std::move(id);
  p.y = std::move(y);
  p.curves = std::move(curves);
  p.log_y = log_y;
  p.xlabel = kPhi;
  p.ylabel = std::move(ylabel);
  return p;
}

FigureSpec poly_e(double e, const std::string& stem, const std::string& note) {
  FigureSpec f;
  f.label = stem;
  f.stem = stem;
  f.group_by = "tau_c";
  f.e_fixed = e;
  f.panels = {panel("a", "P_star", {"P_d", "P_J"}, true, "P*"),
              panel("b", "eta_star", {"eta_d", "eta_J"}, true, "eta*")};
  f.paper_shows =
      "P* (a) and eta* (b) of the bidisperse system against phi for several tau_c*, with the "
      "'-1' forms P_d* = 2 phi_max/(phi_max - phi), eta_d* = B/(phi_max - phi) and the OH forms "
      "P_J* = a (phi_J - phi)^-2, eta_J* = b (phi_J - phi)^-3. " + note;
  f.fits_from = stem;
  return f;
}

FigureSpec poly_log(double e, const std::string& stem, const std::string& from) {
  FigureSpec f = poly_e(e, stem, "");
  f.fits_from = from;
  for (auto& p : f.panels) {
    p.x = "phiJ_minus_phi";
    p.log_x = true;
    p.xlabel = "phi_J - phi";
  }
  f.paper_shows = "P* (a) and eta* (b) against phi_J - phi on log-log axes (phi < phi_J only), "
                  "from the runs of " + from + ": the stiffest tau_c* approach (phi_J - phi)^-2 "
                  "and ^-3; softer disks level off in plateaus ~ tau_c*^(-4/5), ^(-6/5).";
  return f;
}

FigureSpec grad_snap(const std::string& e, const std::string& what) {
  FigureSpec f;
  f.label = "grad_snap_mono_e" + e;
  f.stem = f.label;
  f.kind = FigureKind::profile_snapshot;
  PanelSpec a;
  a.id = "a";
  a.y = "u";
  a.x = "y";
  a.xlabel = "y' = y/sigma_0";
  a.ylabel = "u' = u/(sigma_0/sqrt(m/k))";
  PanelSpec b;
  b.id = "b";
  b.y = "snapshot";
  b.x = "x";
  b.xlabel = "x/sigma_0";
  b.ylabel = "y/sigma_0";
  f.panels = {a, b};
  f.paper_shows = fmt::format("(a) the velocity profile u'(y') and (b) a snapshot of the "
                              "monodisperse system at phi = 0.84, tau_c* = 1.11e-5, e = {}: {}",
                              e, what);
  f.reduced_note = "Shear bands and slip lines need the paper's N = 2401 and long strains; the "
                   "reduced run is too small and too short to settle which pattern forms.";
  return f;
}

std::vector<FigureSpec> build() {
  std::vector<FigureSpec> v;
  {
    FigureSpec f;
    f.label = f.stem = "P_hard";
    f.group_by = "tau_c";
    f.e_fixed = 0.999;
    auto a = panel("a", "P_star", {"P_Q", "P4", "P4_inelastic"}, false, "P*");
    a.phi_hi = 0.6;
    auto b = panel("b", "P_star", {"P_Q"}, true, "P*");
    b.phi_lo = 0.5;
    f.panels = {a, b};
    f.paper_shows = "P* of the monodisperse system at e = 0.999 for several tau_c*, (a) phi < 0.6 "
                    "where the data follow P_Q*, (b) phi > 0.5 where they leave it above 0.7 (below "
                    "for the softest disks, above in the rigid limit).";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = f.stem = "P_elastic";
    f.group_by = "e";
    f.panels = {panel("a", "P_star", {"P_Q", "P4_inelastic"}, true, "P*")};
    f.paper_shows = "P* of the monodisperse system at tau_c* = 1.11e-5 for e = 0.99 ... 0.9999: low "
                    "for e = 0.99 (shear band), above P_Q* for e = 0.999, on P_Q* only for e = 0.9999.";
    f.reduced_note = "e = 0.9999 relaxes over strains far beyond the reduced budget, and the reduced "
                     "tau_c* is softer than the paper's 1.11e-5.";
    v.push_back(f);
  }
  v.push_back(grad_snap("0.99", "a shear band, the gradient only near the edges |y'| > 20."));
  v.push_back(grad_snap("0.999", "uniform shear on average, with density fluctuations."));
  v.push_back(grad_snap("0.9999", "an almost perfect crystal with slip lines."));
  {
    FigureSpec f;
    f.label = f.stem = "eta_hard";
    f.group_by = "tau_c";
    f.e_fixed = 0.999;
    f.panels = {panel("a", "eta_star", {"eta_E", "eta_L", "eta_K"}, true, "eta*"),
                panel("b", "eta_over_E", {"unity", "eta_L/E", "eta_K/E"}, false, "eta*/eta_E*")};
    f.paper_shows = "eta* (a) and eta*/eta_E* (b) of the monodisperse system at e = 0.999 for several "
                    "tau_c*: convergence as tau_c* -> 0, but not to eta_L*, which diverges at "
                    "phi_eta = 0.71 while the data grow Vogel-Fulcher-like and stay finite.";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = f.stem = "eta_elastic";
    f.group_by = "e";
    f.panels = {panel("a", "eta_star", {"eta_E", "eta_L"}, true, "eta*"),
                panel("b", "eta_over_E", {"unity", "eta_L/E"}, false, "eta*/eta_E*")};
    f.paper_shows = "eta* (a) and eta*/eta_E* (b) at tau_c* = 1.11e-5 for e = 0.99, 0.999, 0.9999: "
                    "approaching eta_L* as e -> 1.";
    f.reduced_note = "e = 0.9999 is not relaxed within the reduced strain.";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = "fig:Z";
    f.stem = "fig_Z";
    f.group_by = "tau_c";
    f.e_fixed = 0.999;
    auto b = panel("b", "tau_cE_over_Z", {"unity"}, false, "tau_cE*/Z");
    f.panels = {panel("a", "Z", {}, true, "Z"), b};
    f.paper_shows = "(a) the coordination number Z against phi (monodisperse, e = 0.999, several "
                    "tau_c*): Z -> 0 in the rigid limit; (b) tau_cE*/Z ~ 1 (appendix A).";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = f.stem = "T";
    f.group_by = "e";
    f.panels = {panel("a", "T_star", {"T_K", "T_L", "T_E"}, true, "T*"),
                panel("b", "T_over_E", {"unity", "T_K/E", "T_L/E"}, false, "T*/T_E*")};
    f.paper_shows = "T* (a) and T*/T_E* (b) of the monodisperse system at tau_c* = 1.11e-5 for several "
                    "e: T* approaches T_K* as e -> 1.";
    f.reduced_note = "e = 0.9999 is not relaxed within the reduced strain.";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = f.stem = "P_eta_poly_wide";
    f.group_by = "e,tau_c";
    f.panels = {panel("a", "P_star", {"P_d"}, true, "P*"),
                panel("b", "eta_star", {"eta_d"}, true, "eta*")};
    f.paper_shows = "P* (a) and eta* (b) of the bidisperse system over a wide phi range for several "
                    "tau_c* and e = 0.9, 0.99: almost independent of tau_c* and e below 0.8; P* "
                    "follows P_d* (phi_max = 0.841, prefactor 2 phi_max), eta* follows eta_d* "
                    "(prefactor 7.0) only above ~0.8.";
    f.fits_from = "P_eta_poly_wide";
    v.push_back(f);
  }
  v.push_back(poly_e(0.9, "P_eta_poly_e0.9",
                     "Paper (N = 20000): phi_max = 0.841, A = 2 phi_max, B = 7.0, phi_J = 0.8525, "
                     "a = 0.07, b = 0.002; near phi_J the stiffest disks follow the OH forms."));
  v.push_back(poly_log(0.9, "P_eta_poly_log_e0.9", "P_eta_poly_e0.9"));
  {
    FigureSpec f;
    f.label = f.stem = "scale_P_eta";
    f.group_by = "tau_c";
    f.e_fixed = 0.9;
    f.fits_from = "scale_P_eta";
    PanelSpec a = panel("a", "P_collapse", {}, true, "P* tau_c*^(4/5)");
    PanelSpec b = panel("b", "eta_collapse", {}, true, "eta* tau_c*^(6/5)");
    for (auto* p : {&a, &b}) {
      p->x = "collapse_x";
      p->log_x = true;
      p->xlabel = "(phi_J - phi)/tau_c*^(2/5)";
    }
    f.panels = {a, b};
    f.paper_shows = "The collapse P* tau_c*^(4/5) (a) and eta* tau_c*^(6/5) (b) against "
                    "(phi_J - phi)/tau_c*^(2/5) at e = 0.9: the plateaus near phi_J scale as "
                    "tau_c*^(-4/5) and tau_c*^(-6/5).";
    v.push_back(f);
  }
  v.push_back(poly_e(0.1, "P_eta_poly_e0.1",
                     "Paper: phi_max = 0.841, B = 7.0, phi_J = 0.8525, a = 0.07, b = 0.002; the "
                     "OH forms hold near phi_J, P_d*, eta_d* deviate above 0.83."));
  v.push_back(poly_e(0.99, "P_eta_poly_e0.99",
                     "Paper: phi_max = 0.848, B = 10, phi_J = 0.8525, a = 0.035, b = 0.0015; the OH "
                     "range narrows as e -> 1."));
  v.push_back(poly_e(0.998, "P_eta_poly_e0.998",
                     "Paper: phi_max = 0.851, B = 25, phi_J = 0.8525, a = 0.01, b = 0.001; P_d* and "
                     "P_J* differ only in a small phi range."));
  v.back().reduced_note = "e = 0.998 relaxes slowly: the reduced strain may leave transients.";
  v.push_back(poly_log(0.998, "P_eta_poly_log_e0.998", "P_eta_poly_e0.998"));
  {
    FigureSpec f;
    f.label = f.stem = "phase";
    f.kind = FigureKind::phase;
    PanelSpec a;
    a.id = "a";
    a.y = "one_minus_e";
    a.log_y = true;
    a.xlabel = "phi";
    a.ylabel = "1 - e";
    f.panels = {a};
    f.paper_shows = "A schematic (phi, e) phase diagram: the -1 region (P_d*, eta_d*) at low phi and "
                    "the OH region (P_J*, eta_J*) at high phi, the OH region narrowing and vanishing "
                    "as e -> 1; the criterion tau_omega* << 0.01 (OH) vs >> 0.01 (-1).";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = f.stem = "tauE_poly_elastic";
    f.group_by = "e";
    f.panels = {panel("a", "tau_E_star", {}, true, "tau_E*"),
                panel("b", "tau_cE_star", {}, true, "tau_cE*")};
    f.paper_shows = "tau_E* (a) and tau_cE* (b) against phi for several e at tau_c* = 1.1e-5: neither "
                    "is monotonic in phi and e, so neither can be the crossover criterion.";
    v.push_back(f);
  }
  {
    FigureSpec f;
    f.label = f.stem = "tauw_poly_elastic";
    f.group_by = "e";
    f.panels = {panel("a", "tau_omega_star", {"tau_omega_0.01"}, true, "tau_omega*"),
                panel("b", "tau_c_omega_star", {}, true, "tau_c_omega*")};
    f.paper_shows = "tau_omega* (a) and tau_c_omega* (b) against phi for several e at tau_c* = 1.1e-5: "
                    "both monotonic; tau_omega* decreases with phi and increases with e.";
    v.push_back(f);
  }
  return v;
}

}  // namespace

const std::vector<FigureSpec>& figure_catalog() {
  static const std::vector<FigureSpec> c = build();
  return c;
}

const FigureSpec* find_figure(const std::string& stem) {
  for (const auto& f : figure_catalog())
    if (f.stem == stem) return &f;
  return nullptr;
}

}  // namespace jamflow::reports
