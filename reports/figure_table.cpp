#include "reports/figure_table.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace jamflow::reports {
namespace {

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : ""; }

// Legends may hold commas; CSV cells are quoted only when they do.
std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> panels_of(const FigureTable& t) {
  std::vector<std::string> p;
  for (const auto& r : t.rows)
    if (std::find(p.begin(), p.end(), r.panel) == p.end()) p.push_back(r.panel);
  return p;
}

}  // namespace

const std::vector<std::string>& FigureTable::columns() {
  static const std::vector<std::string> c = {"panel", "kind", "series", "N",     "e",
                                             "tau_c", "phi",  "seed",   "x",     "x_err",
                                             "y",     "y_err", "size",  "run_id"};
  return c;
}

std::string FigureTable::to_csv() const {
  std::string out;
  for (size_t i = 0; i < columns().size(); ++i) out += (i ? "," : "") + columns()[i];
  out += "\n";
  for (const auto& r : rows)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.panel, r.kind,
                       quoted(r.series), cell(r.N), cell(r.e), cell(r.tau_c), cell(r.phi),
                       cell(r.seed), r.x, cell(r.x_err), r.y, cell(r.y_err), cell(r.size), r.run_id);
  return out;
}

std::vector<std::string> FigureTable::series_of(const std::string& panel) const {
  std::vector<std::string> s;
  for (const auto& r : rows)
    if (r.panel == panel && std::find(s.begin(), s.end(), r.series) == s.end())
      s.push_back(r.series);
  return s;
}

std::string FigureTable::to_gnuplot_data() const {
  std::string out;
  bool first = true;
  for (const auto& panel : panels_of(*this))
    for (const auto& series : series_of(panel)) {
      if (!first) out += "\n\n";
      first = false;
      out += fmt::format("# panel {} series {}\n", panel, series);
      for (const auto& r : rows)
        if (r.panel == panel && r.series == series)
          out += fmt::format("{} {} {} {} {}\n", r.x, r.y, r.y_err.value_or(0),
                             r.x_err.value_or(0), r.size.value_or(0));
    }
  return out + "\n";
}

int FigureTable::block_index(const std::string& panel, const std::string& series) const {
  int i = 0;
  for (const auto& p : panels_of(*this))
    for (const auto& s : series_of(p)) {
      if (p == panel && s == series) return i;
      ++i;
    }
  return -1;
}

bool FigureTable::has_kind(const std::string& panel, const std::string& kind) const {
  return std::any_of(rows.begin(), rows.end(),
                     [&](const FigureRow& r) { return r.panel == panel && r.kind == kind; });
}

}  // namespace jamflow::reports
