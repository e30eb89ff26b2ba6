// `jamflow table`: the tidy CSV of done runs whose columns docs/campaign-schema.md fixes.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/table_columns.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace table_columns {

const std::vector<std::string>& observables() {
  static const std::vector<std::string> names = {
      "P_star",        "eta_star",       "T",          "T_star",      "Z",
      "pressure",      "shear_stress",   "viscosity",  "omega",       "collision_rate",
      "tau_E_star",    "tau_cE_star",    "tau_omega_star", "tau_c_omega_star", "mean_flow_energy_ratio"};
  return names;
}

const std::vector<std::string>& resolved_headlines() {
  static const std::vector<std::string> names = {"P_star", "eta_star", "T", "T_star", "Z", "collision_rate"};
  return names;
}

std::vector<std::string> parameters() {
  std::vector<std::string> keys = sim::parameter_keys();
  if (std::find(keys.begin(), keys.end(), "predecessor") == keys.end()) keys.push_back("predecessor");
  return keys;
}

std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<unsigned long long>());
  if (v.is_number_float()) {
    const double x = v.get<double>();
    return std::isfinite(x) ? fmt::format("{}", x) : (std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
  }
  if (v.is_string()) return field(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_array()) {
    std::vector<std::string> parts;
    for (const auto& x : v) parts.push_back(x.is_string() ? x.get<std::string>() : x.dump());
    return field(fmt::format("{}", fmt::join(parts, ";")));
  }
  return field(v.dump());
}

std::string parameter_cell(const RunRecord& r, const std::string& key) {
  const nlohmann::json v = r.params.contains(key) ? r.params[key] : nlohmann::json();
  return key == "initial_temperature" && v.is_null() ? "auto" : cell(v);
}

std::vector<const RunRecord*> done_rows(const WorkspaceReader& ws, const std::vector<RunRecord>& runs,
                                        const std::string& campaign_name) {
  std::vector<const RunRecord*> rows;
  if (campaign_name.empty()) {
    for (const auto& r : runs) rows.push_back(&r);
  } else {
    // The campaign's own order, so a table reads like its campaign file.
    std::map<std::string, const RunRecord*> by_id;
    for (const auto& r : runs) by_id[r.id] = &r;
    for (const auto& id : ws.run_ids_of(campaign_name))
      if (auto it = by_id.find(id); it != by_id.end()) rows.push_back(it->second);
  }
  std::erase_if(rows, [](const RunRecord* r) {
    return r->state != RunState::done || !r->summary.is_object() || !r->params.is_object();
  });
  return rows;
}

}  // namespace table_columns

namespace {
const std::vector<std::string> trailing = {"zeta", "t_c", "gamma_dot", "steps", "strain", "wall_s",
                                           "cpu_s", "particle_steps_per_s"};
}  // namespace

std::string table_csv(const WorkspaceReader& ws, const std::string& campaign_name) {
  using namespace table_columns;
  const auto params = parameters();
  std::vector<std::string> header = {"id", "campaign"};
  header.insert(header.end(), params.begin(), params.end());
  for (const auto& o : observables()) {
    header.push_back(o);
    header.push_back(o + "_err");
  }
  header.insert(header.end(), trailing.begin(), trailing.end());
  // After the fixed columns (so that no column moves): whether each headline's bar is one its
  // run can vouch for (empty when not measured, or made before the engine reported it).
  for (const auto& h : resolved_headlines()) header.push_back(h + "_err_resolved");
  std::string out = fmt::format("{}\n", fmt::join(header, ","));

  const auto runs = ws.runs();
  for (const RunRecord* r : done_rows(ws, runs, campaign_name)) {
    std::vector<std::string> cells = {r->id, field(campaign_name.empty() ? r->campaign : campaign_name)};
    for (const auto& k : params) cells.push_back(parameter_cell(*r, k));
    for (const auto& o : observables()) {
      const auto& s = r->summary;
      const bool has = s.contains(o) && s[o].is_object();
      cells.push_back(has && s[o].contains("mean") ? cell(s[o]["mean"]) : "");
      cells.push_back(has && s[o].contains("err") ? cell(s[o]["err"]) : "");
    }
    for (const auto& t : trailing) cells.push_back(r->summary.contains(t) ? cell(r->summary[t]) : "");
    for (const auto& h : resolved_headlines()) {
      const std::string f = h + "_err_resolved";
      cells.push_back(r->summary.contains(f) ? cell(r->summary[f]) : "");
    }
    out += fmt::format("{}\n", fmt::join(cells, ","));
  }
  return out;
}

}  // namespace jamflow::campaign
