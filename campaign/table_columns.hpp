#pragma once
// What `jamflow table` and `jamflow table --by-point` share: the column lists of
// docs/campaign-schema.md, the cell format, and the done runs in table order.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"

namespace jamflow::campaign::table_columns {

/// The observables of DESIGN.md §6 in table order (each with its `_err` column).
const std::vector<std::string>& observables();
/// The headline observables whose runs report `<name>_err_resolved` (the engine's summary), in
/// the order of their columns after the fixed ones.
const std::vector<std::string>& resolved_headlines();
/// Every parameter key in the order of sim::parameter_keys(), `predecessor` included.
std::vector<std::string> parameters();
/// A CSV field, quoted when it must be.
std::string field(const std::string& s);
/// A JSON value as a cell: numbers as the shortest string that round-trips, lists `;`-joined.
std::string cell(const nlohmann::json& v);
/// A parameter's cell (`initial_temperature` unset prints as `auto`).
std::string parameter_cell(const RunRecord& r, const std::string& key);
/// The done runs of `runs` in table order: all of them, or `campaign_name`'s in its order.
std::vector<const RunRecord*> done_rows(const WorkspaceReader& ws, const std::vector<RunRecord>& runs,
                                        const std::string& campaign_name);

}  // namespace jamflow::campaign::table_columns
