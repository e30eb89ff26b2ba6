#pragma once
// The text of the report: a section per figure (what the paper shows, what we measured, the
// comparison), the fitted-values table, the phase diagram, run statistics, versions and the
// campaign files used.

#include <string>
#include <vector>

#include "reports/figure_outputs.hpp"
#include "reports/fit_plan.hpp"
#include "reports/fitted_values.hpp"
#include "reports/phase_diagram.hpp"
#include "reports/report_document.hpp"
#include "reports/run_statistics.hpp"

namespace jamflow::reports {

struct ReportContent {
  std::string workspace, scale, generated_at, gnuplot;  ///< gnuplot: version or ""
  std::vector<FigureOutputs> figures;
  std::vector<FitRecord> fits;
  std::vector<FittedValue> values;
  std::vector<PhaseRow> phase;
  RunStatistics stats;
  std::vector<std::string> versions;        ///< "jamflow 0.1.0 (commit ...)", engine, gnuplot
  std::vector<std::string> campaign_files;  ///< "campaigns/<name>.json: description"
};

ReportDocument report_document(const ReportContent& c);

}  // namespace jamflow::reports
