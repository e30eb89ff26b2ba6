// `jamflow fit`: read a table, filter it, fit one model with fits::fit, print the JSON.
// Exit 0 on success, 1 when the fit fails, 2 on bad input (file, option or value named).
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "campaign/atomic_file.hpp"
#include "commands.hpp"
#include "fits/fits.hpp"

namespace jamflow::app {
namespace {

struct BadOption : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::optional<double> to_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::pair<std::string, std::string> split_pair(const std::string& s, char sep, const char* option) {
  const auto pos = s.find(sep);
  if (pos == std::string::npos || pos == 0 || pos + 1 == s.size())
    throw BadOption(fmt::format("{} '{}': expected {}", option, s,
                                sep == ':' ? "lo:hi" : (std::string(option) == "--where" ? "col=value" : "k=v")));
  return {s.substr(0, pos), s.substr(pos + 1)};
}

// --fix k=v; also A=2*phi_max (or A=2phi_max) for the paper's tied prefactor, stored as
// the request field "A/phi_max" = 2.
void parse_fix(const std::string& s, fits::FitRequest& r) {
  auto [k, v] = split_pair(s, '=', "--fix");
  if (auto x = to_number(v)) {
    r.fixed[k] = *x;
    return;
  }
  for (const char* crit : {"phi_max", "phi_J", "phi_c"}) {
    const std::string c = crit;
    if (v.size() > c.size() && v.compare(v.size() - c.size(), c.size(), c) == 0) {
      std::string factor = v.substr(0, v.size() - c.size());
      if (!factor.empty() && factor.back() == '*') factor.pop_back();
      if (auto f = to_number(factor)) {
        r.fixed[k + "/" + c] = *f;
        return;
      }
    }
  }
  throw BadOption(fmt::format("--fix '{}': value '{}' is not a number (or FACTOR*phi_max)", s, v));
}

// Through the project's one atomic writer (never half a file); its error names the path.
void write_atomically(const std::string& path, const std::string& text, const char* option) {
  try {
    campaign::write_file_atomic(path, text);
  } catch (const std::runtime_error& e) {
    throw BadOption(fmt::format("{} '{}': {}", option, path, e.what()));
  }
}

}  // namespace

int cmd_fit(const FitOptions& o) {
  try {
    fits::FitRequest r;
    r.model = o.model;
    r.x = o.x;
    r.y = o.y;
    r.err = o.err;
    r.tau_col = o.tau_col;
    r.free_exponents = o.free_exponents;
    if (!o.window.empty()) {
      auto [lo, hi] = split_pair(o.window, ':', "--window");
      auto a = to_number(lo), b = to_number(hi);
      if (!a || !b || !(*a < *b))
        throw BadOption(fmt::format("--window '{}': expected lo:hi with numbers lo < hi", o.window));
      r.window = std::make_pair(*a, *b);
    }
    for (const auto& f : o.fix) parse_fix(f, r);

    fits::Table table = [&] {
      try {
        return fits::Table::read_csv_file(o.table_file);
      } catch (const fits::FitError&) {
        throw;
      } catch (const std::runtime_error& e) {
        throw BadOption(e.what());
      }
    }();
    for (const auto& w : o.where) {
      auto [col, value] = split_pair(w, '=', "--where");
      if (!table.has(col))
        throw BadOption(fmt::format("--where '{}': table '{}' has no column '{}'", w, o.table_file, col));
      const std::size_t before = table.rows.size();
      table = table.where(col, value);
      if (table.rows.empty())
        throw BadOption(fmt::format("--where '{}': no row of '{}' matches ({} rows before)", w,
                                    o.table_file, before));
    }

    const nlohmann::json result = fits::fit(table, r);
    const std::string text = result.dump(2) + "\n";
    if (!o.plot_data.empty())
      write_atomically(o.plot_data, fits::plot_data_csv(table, r, result), "--plot-data");
    if (!o.out.empty()) write_atomically(o.out, text, "--out");
    fmt::print("{}", text);
    return 0;
  } catch (const BadOption& e) {
    fmt::print(stderr, "jamflow fit: {}\n", e.what());
    return 2;
  } catch (const fits::FitInputError& e) {
    fmt::print(stderr, "jamflow fit: {}: {}\n", o.table_file, e.what());
    return 2;
  } catch (const fits::FitError& e) {
    fmt::print(stderr, "jamflow fit: fit failed ({} on {}): {}\n", o.model, o.table_file, e.what());
    return 1;
  }
}

}  // namespace jamflow::app
