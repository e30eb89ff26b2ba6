#pragma once
// Which fits the report makes for each figure, and making them. Every fit is fits::fit on
// the figure's campaign table (saved as OUT/tables/<campaign>.csv) after the same row
// filters `jamflow fit --where` applies, so each value in fits.json equals the output of the
// `jamflow fit` command recorded beside it.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fits/fits.hpp"
#include "reports/campaign_data.hpp"
#include "reports/figure_catalog.hpp"

namespace jamflow::reports {

struct FitRecord {
  std::string key;         ///< "<figure>/<name>", e.g. "P_eta_poly_e0.9/P_J+eta_J"
  std::string figure;      ///< figure stem
  std::string purpose;     ///< one line: what the fit measures
  std::string table_file;  ///< relative to OUT, e.g. "tables/P_eta_poly_e0.9-quick.csv"
  std::vector<std::pair<std::string, std::string>> where;  ///< --where col=value, in order
  fits::FitRequest request;
  /// Tried when the automatic window finds no acceptable fit (the request then records it).
  std::optional<std::pair<double, double>> fallback_window;
  std::string fallback_range_name = "the paper's -1 range";  ///< said in `purpose` when used
  /// A table derived from the campaign's for this fit (written to table_file); the fit uses
  /// it instead of the campaign table.
  std::optional<fits::Table> derived;
  std::optional<nlohmann::json> result;  ///< the JSON of `jamflow fit`
  std::string error;                     ///< why there is no result

  /// The equivalent command line, run from OUT.
  std::string command() const;
  /// fitted {"value","err"} of a parameter, if the fit succeeded and has it.
  std::optional<std::pair<double, double>> param(const std::string& name) const;
};

/// The fits figure `spec` needs from its campaign's table (none for figures without fits).
std::vector<FitRecord> plan_fits(const FigureSpec& spec, const CampaignData& data);

/// Runs each planned fit; a failed fit keeps its FitError message in `error`.
void run_fits(std::vector<FitRecord>& fits, const fits::Table& table);

/// Rows of `table` matching every (column, value) filter, as `jamflow fit --where` keeps them.
fits::Table filtered(const fits::Table& table,
                     const std::vector<std::pair<std::string, std::string>>& where);

/// fits.json: {"<key>": {"figure", "purpose", "table", "command", "result" | "error"}}.
nlohmann::json fits_json(const std::vector<FitRecord>& fits);

/// The value closest to `target` among `values` not above `limit` (nullopt if none).
std::optional<double> nearest_below(const std::vector<double>& values, double target, double limit);

}  // namespace jamflow::reports
