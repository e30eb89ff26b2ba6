// Table: the CSV of `jamflow table` (or any CSV with a header row), cells kept as text.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "fits/fits.hpp"
#include "fits/table_numbers.hpp"

namespace jamflow::fits {
namespace {

// One CSV record: commas separate, double quotes protect commas and "" is a quote.
std::vector<std::string> split_record(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

std::size_t column_index(const Table& t, const std::string& column) {
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    if (t.columns[i] == column) return i;
  throw FitInputError(fmt::format("column '{}' not in the table (columns: {})", column,
                                  fmt::join(t.columns, ", ")));
}

}  // namespace

std::optional<double> parse_number(const std::string& text) {
  std::size_t b = text.find_first_not_of(" \t");
  std::size_t e = text.find_last_not_of(" \t");
  if (b == std::string::npos) return std::nullopt;
  const char* first = text.data() + b;
  const char* last = text.data() + e + 1;
  if (*first == '+') ++first;
  double v = 0;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return v;
}

Table Table::read_csv(std::istream& in) {
  Table t;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto cells = split_record(line);
    if (t.columns.empty()) {
      t.columns = std::move(cells);
      continue;
    }
    if (cells.size() != t.columns.size())
      throw std::runtime_error(fmt::format("CSV line {}: {} cells, header has {}", line_no,
                                           cells.size(), t.columns.size()));
    t.rows.push_back(std::move(cells));
  }
  if (t.columns.empty()) throw std::runtime_error("CSV has no header row");
  return t;
}

Table Table::read_csv_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot read table '{}'", path));
  try {
    return read_csv(in);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("table '{}': {}", path, e.what()));
  }
}

bool Table::has(const std::string& column) const {
  for (const auto& c : columns)
    if (c == column) return true;
  return false;
}

std::vector<double> Table::numbers(const std::string& column) const {
  const std::size_t j = column_index(*this, column);
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto v = parse_number(rows[i][j]);
    if (!v)
      throw FitInputError(fmt::format("column '{}', row {}: '{}' is not a number", column,
                                      i + 1, rows[i][j]));
    out.push_back(*v);
  }
  return out;
}

bool same_value(double a, double b) {
  // Campaign values are rounded to 12 significant digits: equal within that.
  return std::abs(a - b) <= 1e-11 * std::max(std::abs(a), std::abs(b)) || a == b;
}

Table Table::where(const std::string& column, const std::string& value) const {
  const std::size_t j = column_index(*this, column);
  const auto wanted = parse_number(value);
  Table out;
  out.columns = columns;
  for (const auto& row : rows) {
    const auto have = parse_number(row[j]);
    const bool match = (wanted && have) ? same_value(*wanted, *have) : row[j] == value;
    if (match) out.rows.push_back(row);
  }
  return out;
}

}  // namespace jamflow::fits
