#pragma once
// The public surface of reports/: figure tables (CSV), gnuplot scripts and renders, the
// fitted-values table, the phase diagram and the report document. Reports read tables, fit
// results and run files through campaign::WorkspaceReader; they never run anything.

#include <filesystem>
#include <string>

namespace jamflow::reports {

struct ReportOptions {
  std::filesystem::path workspace = "workspace";
  std::filesystem::path out = "paper-report";
  std::string scale;  ///< "tiny" | "quick" | "paper", or empty when unknown (plain `report`)
  bool render = true;  ///< run gnuplot (when installed); false writes tables and scripts only
};

/// Writes OUT/figures/<label>.{csv,gp,png,svg}, OUT/fits.json, OUT/report.md,
/// OUT/report.html from whatever runs are done. Returns the exit code (0, or 1 if a fit the
/// report needs failed).
int write_report(const ReportOptions& options);

/// The fitted-values table (Markdown) of the report last written to `out`
/// (OUT/fitted_values.md), which `reproduce-paper` prints at the end; empty if absent.
std::string fitted_values_text(const std::filesystem::path& out);

}  // namespace jamflow::reports
