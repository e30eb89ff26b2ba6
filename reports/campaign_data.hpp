#pragma once
// The runs behind one figure: its campaign in the workspace (named "<stem>-<scale>", see
// campaigns/tools/generate.py), that campaign's tidy table (exactly `jamflow table
// --campaign NAME`), and how complete it is.

#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"
#include "fits/fits.hpp"

namespace jamflow::reports {

struct CampaignData {
  std::string name;         ///< campaign name in the workspace; empty when none was found
  std::string scale;        ///< "tiny" | "quick" | "paper" | "" (a user campaign named <stem>)
  std::string description;  ///< from WORKSPACE/campaigns/<name>.json
  std::string csv;          ///< campaign::table_csv(ws, name)
  fits::Table table;        ///< csv parsed
  int planned = 0, done = 0, failed = 0;  ///< runs of the campaign by state
  bool partial() const { return done < planned; }
};

/// Finds the campaign of figure `stem`: "<stem>-<scale>" for the requested scale, else the
/// scale with most done runs (ties: paper, quick, tiny), else a campaign named exactly stem.
CampaignData load_campaign_data(const campaign::WorkspaceReader& ws,
                                const std::vector<campaign::RunRecord>& runs,
                                const std::vector<std::string>& campaign_names,
                                const std::string& stem, const std::string& scale);

/// Numeric cell of `row` in `column` (nullopt if the column is absent or the cell empty).
std::optional<double> cell_number(const fits::Table& t, size_t row, const std::string& column);
/// Text cell ("" if absent).
std::string cell_text(const fits::Table& t, size_t row, const std::string& column);
/// The table as CSV (cells quoted when they hold a comma or a quote), header first.
std::string table_to_csv(const fits::Table& t);
/// Distinct numeric values of a column, ascending.
std::vector<double> distinct_values(const fits::Table& t, const std::string& column);

}  // namespace jamflow::reports
