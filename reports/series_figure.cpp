#include "reports/series_figure.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "reports/campaign_data.hpp"
#include "reports/paper_values.hpp"
#include "reports/theory_curves.hpp"

namespace jamflow::reports {
namespace {

const FitRecord* find_fit(const std::vector<FitRecord>& fits, const std::string& key) {
  for (const auto& f : fits)
    if (f.key == key) return &f;
  return nullptr;
}

CurveParams params_of(const FitRecord* f) {
  CurveParams p;
  if (!f || !f->result) return p;
  for (const auto& [k, v] : f->result->items())
    if (v.is_object() && v.contains("value") && v["value"].is_number()) p[k] = v["value"];
  return p;
}

struct Point {
  double y;
  std::optional<double> err;
};

// The quantity a panel plots for one table row (the ratios of figures eta_hard(b), T(b),
// fig:Z(b) and the collapse of scale_P_eta), nullopt if the row lacks it.
std::optional<Point> quantity(const std::string& y, const fits::Table& t, size_t r, double phi,
                              double tau) {
  auto val = [&](const std::string& c) { return cell_number(t, r, c); };
  auto plain = [&](const std::string& c, double scale) -> std::optional<Point> {
    auto v = val(c);
    if (!v) return std::nullopt;
    auto e = val(c + "_err");
    return Point{*v * scale, e ? std::optional<double>(*e * std::abs(scale)) : std::nullopt};
  };
  if (y == "eta_over_E")
    return plain("eta_star", 1 / theory_value("eta_E", phi, 1, {}).value_or(NAN));
  if (y == "T_over_E") return plain("T_star", 1 / theory_value("T_E", phi, 1, {}).value_or(NAN));
  if (y == "P_collapse") return plain("P_star", std::pow(tau, kPlateauExponentP));
  if (y == "eta_collapse") return plain("eta_star", std::pow(tau, kPlateauExponentEta));
  if (y == "tau_cE_over_Z") {
    auto a = val("tau_cE_star"), z = val("Z");
    if (!a || !z || *z == 0) return std::nullopt;
    // Errors combined as if independent: the two come from the same run, so this is an
    // estimate, not a jackknife.
    auto ae = val("tau_cE_star_err"), ze = val("Z_err");
    std::optional<double> err;
    if (ae && ze && *a != 0) err = std::abs(*a / *z) * std::hypot(*ae / *a, *ze / *z);
    return Point{*a / *z, err};
  }
  return plain(y, 1);
}

std::string series_label(const std::string& group_by, double e, double tau) {
  if (group_by == "e") return fmt::format("e={:g}", e);
  if (group_by == "e,tau_c") return fmt::format("e={:g}, tau_c*={:g}", e, tau);
  return fmt::format("tau_c*={:g}", tau);
}

}  // namespace

FigureTable build_series_figure(const FigureSpec& spec, const fits::Table& table,
                                const std::vector<FitRecord>& fits,
                                std::vector<std::string>& notes) {
  FigureTable out;
  const std::string from = spec.fits_from.empty() ? spec.stem : spec.fits_from;
  const CurveParams d_fit = params_of(find_fit(fits, from + "/P_d+eta_d"));
  const CurveParams j_fit = params_of(find_fit(fits, from + "/P_J+eta_J"));

  // φ_J of the abscissae φ_J − φ (log figures) and of the collapse: fitted, else the paper's.
  auto phi_J_for = [&](const std::string& panel_y) {
    std::string key = from + "/P_J+eta_J";
    if (panel_y == "P_collapse") key = from + "/collapse P_star";
    if (panel_y == "eta_collapse") key = from + "/collapse eta_star";
    const FitRecord* f = find_fit(fits, key);
    if (f)
      if (auto p = f->param("phi_J")) return p->first;
    notes.push_back(fmt::format("panel {}: phi_J = {} (the paper's) because the fit {} is "
                                "missing", panel_y, kPaperPhiJ, key));
    return kPaperPhiJ;
  };

  // Rows in series order: softest τ_c* first (as the paper's insets), then e ascending.
  std::vector<size_t> order(table.rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](size_t r) {
    return std::make_tuple(cell_number(table, r, "e").value_or(0),
                           -cell_number(table, r, "tau_c").value_or(0),
                           cell_number(table, r, "phi").value_or(0));
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(a) < key(b); });

  for (const auto& panel : spec.panels) {
    const bool needs_J = panel.x != "phi";
    const double phi_J = needs_J ? phi_J_for(panel.y) : kPaperPhiJ;
    double lo = 1, hi = 0;
    std::vector<double> es;
    for (size_t r : order) {
      auto phi = cell_number(table, r, "phi");
      auto tau = cell_number(table, r, "tau_c");
      auto e = cell_number(table, r, "e");
      if (!phi || !tau || !e) continue;
      if ((panel.phi_lo && *phi < *panel.phi_lo - 1e-12) ||
          (panel.phi_hi && *phi > *panel.phi_hi + 1e-12))
        continue;
      if (needs_J && *phi >= phi_J) continue;  // the log plots show φ < φ_J only
      auto q = quantity(panel.y, table, r, *phi, *tau);
      if (!q || !std::isfinite(q->y)) continue;
      FigureRow row;
      row.panel = panel.id;
      row.kind = "data";
      row.series = series_label(spec.group_by, *e, *tau);
      row.N = cell_number(table, r, "N");
      row.e = e;
      row.tau_c = tau;
      row.phi = phi;
      row.seed = cell_number(table, r, "seed");
      row.x = panel.x == "phiJ_minus_phi" ? phi_J - *phi
              : panel.x == "collapse_x"   ? (phi_J - *phi) / std::pow(*tau, kCollapseXExponent)
                                          : *phi;
      row.y = q->y;
      row.y_err = q->err;
      row.run_id = cell_text(table, r, "id");
      out.rows.push_back(row);
      lo = std::min(lo, *phi);
      hi = std::max(hi, *phi);
      if (std::find(es.begin(), es.end(), *e) == es.end()) es.push_back(*e);
    }
    if (panel.phi_lo) lo = std::min(lo, *panel.phi_lo);
    if (panel.phi_hi) hi = std::max(hi, *panel.phi_hi);
    if (hi <= lo) {
      lo = panel.phi_lo.value_or(0.05);
      hi = panel.phi_hi.value_or(0.9);
    }
    if (es.empty() && spec.e_fixed > 0) es.push_back(spec.e_fixed);

    // Theory curves: the fitted scaling forms (kind "fit") beside the paper's (kind "paper");
    // the closed forms of section 2 (kind "theory").
    auto add_curve = [&](const std::string& name, const std::string& kind,
                         const CurveParams& p, double e) {
      const std::string label =
          (kind == "fit" ? "fit " : kind == "paper" ? "paper " : "") + curve_label(name, p, e);
      for (double phi : phi_samples(lo, hi)) {
        auto v = theory_value(name, phi, e, p);
        if (!v) continue;
        FigureRow row;
        row.panel = panel.id;
        row.kind = kind;
        row.series = label;
        row.phi = phi;
        if (name == "P4_inelastic") row.e = e;
        row.x = panel.x == "phiJ_minus_phi" ? phi_J - phi : phi;
        if (panel.x == "phiJ_minus_phi" && row.x <= 0) continue;
        row.y = *v;
        out.rows.push_back(row);
      }
    };
    for (const auto& name : panel.curves) {
      const bool scaling = name == "P_d" || name == "eta_d" || name == "P_J" || name == "eta_J";
      if (!scaling) {
        if (name == "P4_inelastic")
          for (double e : es) add_curve(name, "theory", {}, e);
        else
          add_curve(name, "theory", {}, 1);
        continue;
      }
      const bool is_d = name == "P_d" || name == "eta_d";
      if (spec.stem == "P_eta_poly_wide") {
        for (double e : es) {
          auto p = params_of(find_fit(fits, fmt::format("{}/P_d+eta_d e={}", from, e)));
          if (!p.empty()) add_curve(name, "fit", p, e);
        }
      } else if (!(is_d ? d_fit : j_fit).empty()) {
        add_curve(name, "fit", is_d ? d_fit : j_fit, spec.e_fixed);
      }
      const double e_paper = spec.e_fixed > 0 ? spec.e_fixed : 0.9;
      if (auto pv = paper_values(e_paper)) {
        CurveParams p = is_d ? CurveParams{{"phi_max", pv->phi_max}, {"A", pv->A()}, {"B", pv->B}}
                             : CurveParams{{"phi_J", pv->phi_J}, {"a", pv->a}, {"b", pv->b}};
        add_curve(name, "paper", p, e_paper);
      }
    }
  }
  return out;
}

}  // namespace jamflow::reports
