#pragma once
// Everything the report holds about one figure: its campaign's data, its table, the files
// written for it and what the reader must be told (partial data, reduced fidelity, notes).

#include <string>
#include <vector>

#include "reports/campaign_data.hpp"
#include "reports/figure_catalog.hpp"
#include "reports/figure_table.hpp"

namespace jamflow::reports {

struct FigureOutputs {
  const FigureSpec* spec = nullptr;
  CampaignData data;
  FigureTable table;
  std::vector<std::string> notes;
  std::string render_error;  ///< empty when the PNG/SVG were made
  bool rendered = false;

  /// "complete", "partial (k of n runs done)" or "no runs".
  std::string status() const;
  /// Non-empty when the figure was made at a reduced scale (every scale but paper).
  std::string fidelity() const;
};

}  // namespace jamflow::reports
