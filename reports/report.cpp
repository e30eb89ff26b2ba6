// write_report: tables → fits → figure tables and plots → fits.json, fitted values, the
// phase diagram → report.md and report.html. Reports read the workspace; they never run.

#include "reports/report.hpp"

#include <fmt/core.h>

#include <ctime>
#include <filesystem>
#include <set>

#include "campaign/campaign.hpp"
#include "jamflow/version.hpp"
#include "reports/atomic_file.hpp"
#include "reports/campaign_data.hpp"
#include "reports/figure_catalog.hpp"
#include "reports/figure_outputs.hpp"
#include "reports/fit_plan.hpp"
#include "reports/fitted_values.hpp"
#include "reports/gnuplot_script.hpp"
#include "reports/phase_diagram.hpp"
#include "reports/profile_figure.hpp"
#include "reports/report_sections.hpp"
#include "reports/run_statistics.hpp"
#include "reports/series_figure.hpp"
#include "sim/engine.hpp"

namespace jamflow::reports {
namespace {

namespace fs = std::filesystem;

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string engine_version_or_note() {
  try {
    return sim::engine_version();
  } catch (const std::exception& e) {
    return std::string("unknown (") + e.what() + ")";
  }
}

// The campaign files as run, copied beside the report so it names exactly what produced it.
std::vector<std::string> copy_campaign_files(const fs::path& workspace, const fs::path& out) {
  std::vector<std::string> listed;
  const fs::path dir = workspace / "campaigns";
  if (!fs::is_directory(dir)) return listed;
  std::set<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.insert(e.path());
  for (const auto& p : files) {
    const std::string text = read_file(p);
    write_file_atomic(out / "campaigns" / p.filename(), text);
    std::string description;
    try {
      description = nlohmann::json::parse(text).value("description", "");
    } catch (const std::exception&) {
    }
    listed.push_back(fmt::format("campaigns/{}: {}", p.filename().string(), description));
  }
  return listed;
}

}  // namespace

std::string fitted_values_text(const std::filesystem::path& out) {
  try {
    return read_file(out / "fitted_values.md");
  } catch (const std::exception&) {
    return "";
  }
}

int write_report(const ReportOptions& options) {
  const campaign::WorkspaceReader ws(options.workspace);
  const auto runs = ws.runs();
  const auto names = ws.campaign_names();
  const fs::path out = options.out;
  const fs::path figdir = out / "figures";

  ReportContent c;
  c.workspace = options.workspace.string();
  c.scale = options.scale;
  c.generated_at = utc_now();
  c.gnuplot = gnuplot_version();

  // 1. Each figure's campaign table, saved once per campaign: the input of every fit.
  std::set<std::string> saved;
  for (const auto& spec : figure_catalog()) {
    FigureOutputs f;
    f.spec = &spec;
    f.data = load_campaign_data(ws, runs, names, spec.stem, options.scale);
    if (!f.data.name.empty() && saved.insert(f.data.name).second)
      write_file_atomic(out / "tables" / (f.data.name + ".csv"), f.data.csv);
    c.figures.push_back(std::move(f));
  }
  if (c.scale.empty())
    for (const auto& f : c.figures)
      if (!f.data.scale.empty()) c.scale = f.data.scale;

  // 2. The fits, on exactly those tables.
  for (const auto& f : c.figures) {
    auto planned = plan_fits(*f.spec, f.data);
    for (const auto& fit : planned)
      if (fit.derived) write_file_atomic(out / fit.table_file, table_to_csv(*fit.derived));
    run_fits(planned, f.data.table);
    c.fits.insert(c.fits.end(), planned.begin(), planned.end());
  }
  c.values = fitted_values(c.fits);

  // 3. Figure tables, scripts, renders.
  for (auto& f : c.figures) {
    if (f.spec->kind == FigureKind::series) {
      f.table = build_series_figure(*f.spec, f.data.table, c.fits, f.notes);
    } else if (f.spec->kind == FigureKind::profile_snapshot) {
      f.table = build_profile_figure(ws, f.data.table, f.notes);
    } else {
      c.phase = phase_rows(c.fits, f.data.table);
      f.table = build_phase_figure(c.phase);
    }
    const std::string title = fmt::format("{} ({}{})", f.spec->label,
                                          f.data.scale.empty() ? "no runs" : f.data.scale + " scale",
                                          f.data.partial() ? ", partial" : "");
    write_file_atomic(figdir / (f.spec->stem + ".csv"), f.table.to_csv());
    write_file_atomic(figdir / (f.spec->stem + ".dat"), f.table.to_gnuplot_data());
    write_file_atomic(figdir / (f.spec->stem + ".gp"), gnuplot_script(*f.spec, f.table, title));
    if (!options.render) {
      f.render_error = "rendering was switched off";
    } else if (c.gnuplot.empty()) {
      f.render_error = "gnuplot is not installed";
    } else {
      f.render_error = render_figure(figdir, f.spec->stem);
      f.rendered = f.render_error.empty();
    }
  }

  // 4. Fits, values, document.
  write_file_atomic(out / "fits.json", fits_json(c.fits).dump(2) + "\n");
  write_file_atomic(out / "fitted_values.csv", fitted_values_csv(c.values));
  write_file_atomic(out / "fitted_values.md", fitted_values_markdown(c.values));
  c.stats = run_statistics(runs);
  c.versions = {fmt::format("jamflow {} (commit {}, {} build)", jamflow::version,
                            jamflow::git_commit, jamflow::build_type),
                "engine " + engine_version_or_note(),
                c.gnuplot.empty() ? "gnuplot: not installed" : c.gnuplot};
  c.campaign_files = copy_campaign_files(options.workspace, out);
  const ReportDocument doc = report_document(c);
  write_file_atomic(out / "report.md", doc.markdown());
  write_file_atomic(out / "report.html", doc.html(out));

  for (const auto& fit : c.fits)
    if (!fit.result) return 1;  // the report is complete; a fit it needs did not converge
  return 0;
}

}  // namespace jamflow::reports
