// Reading fit points out of a Table: skipping unmeasured rows, sorting, windowing.
#include "fits/series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fits/table_numbers.hpp"

namespace jamflow::fits {
namespace {

std::size_t index_of(const Table& t, const std::string& column, const char* role) {
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    if (t.columns[i] == column) return i;
  throw FitInputError(fmt::format("{} column '{}' not in the table (columns: {})", role, column,
                                  fmt::join(t.columns, ", ")));
}

double cell_number(const Table& t, std::size_t row, std::size_t col) {
  auto v = parse_number(t.rows[row][col]);
  if (!v || !std::isfinite(*v))
    throw FitInputError(fmt::format("column '{}', row {}: '{}' is not a number", t.columns[col],
                                    row + 1, t.rows[row][col]));
  return *v;
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t") == std::string::npos; }

}  // namespace

Series read_series(const Table& table, const std::string& x, const std::string& y,
                   const std::string& err,
                   const std::optional<std::pair<double, double>>& window) {
  const std::size_t jx = index_of(table, x, "x");
  const std::size_t jy = index_of(table, y, "y");
  std::optional<std::size_t> je;
  if (!err.empty())
    je = index_of(table, err, "error");
  else if (table.has(y + "_err"))
    je = index_of(table, y + "_err", "error");

  Series s;
  s.errors_given = je.has_value();
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (blank(table.rows[r][jy]) || (je && blank(table.rows[r][*je]))) {
      ++s.skipped;
      continue;
    }
    const double xv = cell_number(table, r, jx);
    if (window && (xv < window->first || xv > window->second)) continue;
    const double yv = cell_number(table, r, jy);
    double ev = 1.0;
    if (je) {
      ev = cell_number(table, r, *je);
      if (!(ev > 0))
        throw FitInputError(fmt::format("column '{}', row {}: error {} is not positive",
                                        table.columns[*je], r + 1, ev));
    }
    s.x.push_back(xv);
    s.y.push_back(yv);
    s.err.push_back(ev);
    s.rows.push_back(r);
  }
  // Sort by x (stable: replicas keep their table order).
  std::vector<std::size_t> idx(s.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return s.x[a] < s.x[b]; });
  Series sorted;
  sorted.errors_given = s.errors_given;
  sorted.skipped = s.skipped;
  for (auto i : idx) {
    sorted.x.push_back(s.x[i]);
    sorted.y.push_back(s.y[i]);
    sorted.err.push_back(s.err[i]);
    sorted.rows.push_back(s.rows[i]);
  }
  return sorted;
}

Series restrict(const Series& s, double lo, double hi) {
  Series out;
  out.errors_given = s.errors_given;
  out.skipped = s.skipped;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.x[i] < lo || s.x[i] > hi) continue;
    out.x.push_back(s.x[i]);
    out.y.push_back(s.y[i]);
    out.err.push_back(s.err[i]);
    out.rows.push_back(s.rows[i]);
  }
  return out;
}

}  // namespace jamflow::fits
