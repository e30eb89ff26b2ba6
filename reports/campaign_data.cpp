#include "reports/campaign_data.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace jamflow::reports {
namespace {

int column_index(const fits::Table& t, const std::string& column) {
  auto it = std::find(t.columns.begin(), t.columns.end(), column);
  return it == t.columns.end() ? -1 : static_cast<int>(it - t.columns.begin());
}

std::string read_description(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return "";
  try {
    auto j = nlohmann::json::parse(in);
    return j.value("description", "");
  } catch (const std::exception&) {
    return "";
  }
}

}  // namespace

std::optional<double> cell_number(const fits::Table& t, size_t row, const std::string& column) {
  int c = column_index(t, column);
  if (c < 0 || row >= t.rows.size() || static_cast<size_t>(c) >= t.rows[row].size())
    return std::nullopt;
  const std::string& s = t.rows[row][static_cast<size_t>(c)];
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') return std::nullopt;
  return v;
}

std::string cell_text(const fits::Table& t, size_t row, const std::string& column) {
  int c = column_index(t, column);
  if (c < 0 || row >= t.rows.size() || static_cast<size_t>(c) >= t.rows[row].size()) return "";
  return t.rows[row][static_cast<size_t>(c)];
}

std::string table_to_csv(const fits::Table& t) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s;
    for (size_t i = 0; i < cells.size(); ++i) {
      const std::string& c = cells[i];
      if (i) s += ',';
      if (c.find_first_of(",\"\n") == std::string::npos) {
        s += c;
        continue;
      }
      s += '"';
      for (char ch : c) s += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      s += '"';
    }
    return s + "\n";
  };
  std::string out = line(t.columns);
  for (const auto& r : t.rows) out += line(r);
  return out;
}

std::vector<double> distinct_values(const fits::Table& t, const std::string& column) {
  std::vector<double> v;
  for (size_t r = 0; r < t.rows.size(); ++r)
    if (auto x = cell_number(t, r, column))
      if (std::find(v.begin(), v.end(), *x) == v.end()) v.push_back(*x);
  std::sort(v.begin(), v.end());
  return v;
}

CampaignData load_campaign_data(const campaign::WorkspaceReader& ws,
                                const std::vector<campaign::RunRecord>& runs,
                                const std::vector<std::string>& names, const std::string& stem,
                                const std::string& scale) {
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  auto done_count = [&](const std::string& n) {
    auto ids = ws.run_ids_of(n);
    return std::count_if(runs.begin(), runs.end(), [&](const campaign::RunRecord& r) {
      return r.state == campaign::RunState::done &&
             std::find(ids.begin(), ids.end(), r.id) != ids.end();
    });
  };
  CampaignData d;
  if (!scale.empty() && has(stem + "-" + scale)) {
    d.name = stem + "-" + scale;
    d.scale = scale;
  } else {
    long best = -1;
    for (const char* s : {"paper", "quick", "tiny"}) {
      const std::string n = stem + "-" + s;
      if (!has(n)) continue;
      long c = static_cast<long>(done_count(n));
      if (c > best) {
        best = c;
        d.name = n;
        d.scale = s;
      }
    }
    if (d.name.empty() && has(stem)) d.name = stem;
  }
  if (d.name.empty()) return d;

  d.description = read_description(ws.dir() / "campaigns" / (d.name + ".json"));
  const auto ids = ws.run_ids_of(d.name);
  d.planned = static_cast<int>(ids.size());
  for (const auto& r : runs) {
    if (std::find(ids.begin(), ids.end(), r.id) == ids.end()) continue;
    if (r.state == campaign::RunState::done) ++d.done;
    if (r.state == campaign::RunState::failed) ++d.failed;
  }
  d.csv = campaign::table_csv(ws, d.name);
  std::istringstream in(d.csv);
  d.table = fits::Table::read_csv(in);
  return d;
}

}  // namespace jamflow::reports
