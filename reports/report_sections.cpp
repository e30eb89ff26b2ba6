#include "reports/report_sections.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace jamflow::reports {
namespace {

std::string opt(const std::optional<double>& v, const char* f = "{:.4g}") {
  return v ? fmt::format(fmt::runtime(f), *v) : "—";
}

std::string pm(const std::optional<std::pair<double, double>>& v) {
  return v ? fmt::format("{:.4g} ± {:.2g}", v->first, v->second) : "—";
}

std::vector<std::vector<std::string>> value_rows(const std::vector<FittedValue>& vs) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& v : vs)
    rows.push_back({v.quantity, opt(v.e, "{:g}"), v.value ? opt(v.value) : "missing: " + v.missing,
                    opt(v.err, "{:.2g}"), opt(v.paper, "{:g}"), opt(v.deviation(), "{:+.1f}"),
                    v.fit_key});
  return rows;
}

const std::vector<std::string> kValueHeader = {"quantity", "e", "ours", "± err", "paper",
                                               "(ours − paper)/err", "fit (fits.json key)"};

void figure_section(ReportDocument& d, const ReportContent& c, const FigureOutputs& f) {
  d.heading(fmt::format("Figure {}", f.spec->label), 3);
  d.paragraph("Status: " + f.status() + ".");
  if (auto fid = f.fidelity(); !fid.empty()) d.paragraph(fid);
  d.paragraph("The paper shows: " + f.spec->paper_shows);
  if (!f.data.name.empty())
    d.paragraph(fmt::format("We ran: campaign {} — {}", f.data.name, f.data.description));
  if (f.rendered)
    d.image("figures/" + f.spec->stem + ".png", f.spec->label);
  else
    d.paragraph("Not rendered: " + f.render_error + ". The table and the gnuplot script are "
                "written: figures/" + f.spec->stem + ".csv, .gp.");
  d.paragraph(fmt::format("Files: figures/{0}.csv (tidy table), figures/{0}.gp and .dat (gnuplot), "
                          "figures/{0}.png, figures/{0}.svg; runs: tables/{1}.csv.",
                          f.spec->stem, f.data.name.empty() ? "(none)" : f.data.name));
  std::vector<FittedValue> mine;
  for (const auto& v : c.values)
    if (v.fit_key.rfind(f.spec->stem + "/", 0) == 0) mine.push_back(v);
  if (!mine.empty()) {
    d.paragraph("Comparison with the paper (fitted here, ± one standard error):");
    d.table(kValueHeader, value_rows(mine));
    std::vector<std::string> cmds;
    for (const auto& fit : c.fits)
      if (fit.figure == f.spec->stem) cmds.push_back(fit.command());
    d.paragraph("Each value is reproduced, from the report directory, by:");
    std::string joined;
    for (const auto& s : cmds) joined += s + "\n";
    d.code(joined);
  }
  if (f.spec->stem.rfind("P_eta_poly", 0) == 0 || f.spec->stem == "scale_P_eta")
    d.paragraph(kEtaNormalisationNote);
  if (!f.notes.empty()) d.bullets(f.notes);
}

void phase_section(ReportDocument& d, const ReportContent& c) {
  d.heading("Phase diagram: the −1 and OH regimes", 2);
  d.paragraph("The paper's figure `phase` is a schematic. Here every line is measured at the "
              "stiffest tau_c* of the scale, the rigid-limit proxy: the crossover phi_x(e) from "
              "fits' crossover model (below phi_x the −1 forms P_d*, eta_d* hold, above it the OH "
              "forms P_J*, eta_J*), phi_max(e) and phi_J(e), and the phi where the measured "
              "tau_omega*(phi) crosses 0.01 — the paper's criterion (tau_omega* << 0.01 OH, >> 0.01 "
              "−1). The vertical axis is 1 − e on a log scale.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : c.phase)
    rows.push_back({fmt::format("{:g}", r.e), pm(r.phi_cross), opt(r.phi_tau_omega),
                    r.tau_omega_note, pm(r.phi_max), pm(r.phi_J)});
  d.table({"e", "phi_x (crossover)", "phi at tau_omega* = 0.01", "note", "phi_max", "phi_J"}, rows);
  // The paper's claim: the −1 region widens (φ_× grows) as e → 1.
  std::vector<std::pair<double, double>> xs;
  for (const auto& r : c.phase)
    if (r.phi_cross) xs.emplace_back(r.e, r.phi_cross->first);
  if (xs.size() >= 2) {
    bool grows = std::is_sorted(xs.begin(), xs.end(),
                                [](auto& a, auto& b) { return a.second < b.second; });
    d.paragraph(fmt::format("Measured: phi_x(e) {} with e over e = {:g} … {:g} (the paper: the OH "
                            "region narrows and the −1 region widens as e → 1).",
                            grows ? "increases monotonically" : "does not increase monotonically",
                            xs.front().first, xs.back().first));
  } else {
    d.paragraph("Too few crossover fits to say how phi_x depends on e.");
  }
}

}  // namespace

ReportDocument report_document(const ReportContent& c) {
  ReportDocument d;
  d.heading("jamflow report: Otsuki, Hayakawa, Luding (2010), Prog. Theor. Phys. Suppl. 184", 1);
  int complete = 0, partial = 0, empty = 0;
  for (const auto& f : c.figures) {
    if (f.data.done == 0) ++empty;
    else if (f.data.partial()) ++partial;
    else ++complete;
  }
  d.paragraph(fmt::format("Workspace {}, scale {}, generated {}. Figures: {} complete, {} partial, "
                          "{} without runs.", c.workspace, c.scale.empty() ? "(as found)" : c.scale,
                          c.generated_at, complete, partial, empty));
  if (c.gnuplot.empty())
    d.paragraph("gnuplot is not installed: the figure tables (CSV) and gnuplot scripts are written, "
                "the PNG/SVG renders are not. Install gnuplot and run `jamflow report` again.");
  if (c.scale != "paper")
    d.paragraph("This is not the paper scale: figures are made at reduced fidelity (smaller N, "
                "softer disks, shorter strains) and each section says what that costs.");

  d.heading("Fitted values beside the paper's", 2);
  d.paragraph("Deviation in units of our standard error. " + std::string(kEtaNormalisationNote));
  d.table(kValueHeader, value_rows(c.values));
  d.paragraph("Every value is in fits.json in the shape of `jamflow fit`, with the command that "
              "reproduces it; fitted_values.csv holds this table.");

  phase_section(d, c);

  d.heading("Figures", 2);
  for (const auto& f : c.figures) figure_section(d, c, f);

  d.heading("Run statistics", 2);
  std::vector<std::vector<std::string>> rows;
  for (const auto& [state, n] : c.stats.by_state) rows.push_back({state, std::to_string(n)});
  rows.push_back({"total", std::to_string(c.stats.total)});
  d.table({"state", "runs"}, rows);
  d.paragraph(fmt::format("Done runs: {:.3g} particle-steps, {:.3g} core-hours (wall time × threads), "
                          "{:.3g} CPU-hours (measured).",
                          c.stats.particle_steps, c.stats.core_hours, c.stats.cpu_hours));
  if (!c.stats.failures.empty()) {
    d.paragraph("Failed runs:");
    d.bullets(c.stats.failures);
  }

  d.heading("Versions and campaign files", 2);
  d.bullets(c.versions);
  d.paragraph("Campaign files as run (copied to campaigns/ beside this report):");
  d.bullets(c.campaign_files);
  return d;
}

}  // namespace jamflow::reports
