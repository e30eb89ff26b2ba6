#include "reports/phase_diagram.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "reports/campaign_data.hpp"
#include "reports/paper_values.hpp"

namespace jamflow::reports {
namespace {

constexpr double kCriterion = 0.01;  // τ_ω* ≪ 0.01: OH, ≫ 0.01: −1 (conclusion)

const FitRecord* find_fit(const std::vector<FitRecord>& fits, const std::string& key) {
  for (const auto& f : fits)
    if (f.key == key) return &f;
  return nullptr;
}

}  // namespace

std::optional<double> tau_omega_crossing(const fits::Table& table, double e, std::string& note) {
  std::vector<std::pair<double, double>> pts;  // (φ, τ_ω*)
  for (size_t r = 0; r < table.rows.size(); ++r) {
    auto re = cell_number(table, r, "e");
    auto phi = cell_number(table, r, "phi");
    auto t = cell_number(table, r, "tau_omega_star");
    if (re && phi && t && std::abs(*re - e) < 1e-12 && *t > 0) pts.emplace_back(*phi, *t);
  }
  std::sort(pts.begin(), pts.end());
  if (pts.size() < 2) {
    note = "fewer than two tau_omega* points";
    return std::nullopt;
  }
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double a = std::log(pts[i].second / kCriterion);
    const double b = std::log(pts[i + 1].second / kCriterion);
    if (a == 0) return pts[i].first;
    if ((a > 0) != (b > 0)) {
      const double t = a / (a - b);
      return pts[i].first + t * (pts[i + 1].first - pts[i].first);
    }
  }
  note = pts.front().second > kCriterion
             ? fmt::format("tau_omega* > 0.01 on the whole grid (phi <= {})", pts.back().first)
             : fmt::format("tau_omega* < 0.01 on the whole grid (phi >= {})", pts.front().first);
  return std::nullopt;
}

std::vector<PhaseRow> phase_rows(const std::vector<FitRecord>& fits, const fits::Table& tau_table) {
  std::vector<double> es = distinct_values(tau_table, "e");
  for (const auto& f : fits)
    if (f.figure.rfind("P_eta_poly_e", 0) == 0) {
      double e = std::stod(f.figure.substr(std::string("P_eta_poly_e").size()));
      if (std::find(es.begin(), es.end(), e) == es.end()) es.push_back(e);
    }
  std::sort(es.begin(), es.end());
  std::vector<PhaseRow> rows;
  for (double e : es) {
    PhaseRow row;
    row.e = e;
    const std::string fig = fmt::format("P_eta_poly_e{}", e);
    if (auto* f = find_fit(fits, fig + "/crossover")) row.phi_cross = f->param("phi_cross");
    if (auto* f = find_fit(fits, fig + "/P_d+eta_d")) row.phi_max = f->param("phi_max");
    if (auto* f = find_fit(fits, fig + "/P_J+eta_J")) row.phi_J = f->param("phi_J");
    row.phi_tau_omega = tau_omega_crossing(tau_table, e, row.tau_omega_note);
    rows.push_back(row);
  }
  return rows;
}

FigureTable build_phase_figure(const std::vector<PhaseRow>& rows) {
  FigureTable t;
  auto add = [&](const std::string& kind, const std::string& series, double e, double phi,
                 std::optional<double> err) {
    FigureRow r;
    r.panel = "a";
    r.kind = kind;
    r.series = series;
    r.e = e;
    r.x = phi;
    r.x_err = err;
    r.y = 1 - e;
    t.rows.push_back(r);
  };
  for (const auto& r : rows)
    if (r.phi_cross) add("data", "crossover phi_x(e)", r.e, r.phi_cross->first, r.phi_cross->second);
  for (const auto& r : rows)
    if (r.phi_max) add("data", "phi_max(e) (fit P_d+eta_d)", r.e, r.phi_max->first, r.phi_max->second);
  for (const auto& r : rows)
    if (r.phi_J) add("data", "phi_J(e) (fit P_J+eta_J)", r.e, r.phi_J->first, r.phi_J->second);
  for (const auto& r : rows)
    if (r.phi_tau_omega) add("contour", "tau_omega* = 0.01", r.e, *r.phi_tau_omega, std::nullopt);
  for (const auto& r : rows)
    if (auto pv = paper_values(r.e)) add("paper", "paper phi_max(e)", r.e, pv->phi_max, std::nullopt);
  for (const auto& r : rows)
    if (auto pv = paper_values(r.e)) add("paper", "paper phi_J", r.e, pv->phi_J, std::nullopt);
  return t;
}

}  // namespace jamflow::reports
