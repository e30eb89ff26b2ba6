#pragma once
// Synthetic tables for the fits suites: known curves, Gaussian noise of a given relative
// size from gsl_rng (fixed seeds, so every run of a test sees the same numbers), and honest
// error bars (σ = rel · y_true).

#include <fmt/format.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fits/fits.hpp"

namespace jamflow::fits::testing {

struct Rng {
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> r{gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free};
  explicit Rng(unsigned long seed) { gsl_rng_set(r.get(), seed); }
  double normal() { return gsl_ran_gaussian(r.get(), 1.0); }
};

/// lo, lo + step, ... hi, each rounded to 12 significant digits as campaign sweeps are (so
/// 0.80 + 20·0.0025 is 0.85, inside a window ending at 0.85).
inline std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> v;
  for (int i = 0; lo + i * step <= hi + 1e-9 * step; ++i)
    v.push_back(std::stod(fmt::format("{:.12g}", lo + i * step)));
  return v;
}

/// A table built column by column (numbers printed as shortest round-trip strings).
struct TableBuilder {
  Table t;
  void column(const std::string& name, const std::vector<double>& v) {
    if (t.rows.empty()) t.rows.resize(v.size());
    t.columns.push_back(name);
    for (std::size_t i = 0; i < v.size(); ++i) t.rows[i].push_back(fmt::format("{}", v[i]));
  }
  /// Column `name` = f(x) with relative noise `rel`, and `name_err` = rel·f(x).
  void noisy(const std::string& name, const std::vector<double>& x,
             const std::function<double(std::size_t, double)>& f, double rel, Rng& rng) {
    std::vector<double> y, e;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double truth = f(i, x[i]);
      y.push_back(truth * (1 + rel * rng.normal()));
      e.push_back(rel * truth);
    }
    column(name, y);
    column(name + "_err", e);
  }
};

/// Within `k` standard errors of the truth.
inline bool within(const nlohmann::json& p, double truth, double k = 3) {
  return std::abs(p.at("value").get<double>() - truth) <= k * p.at("err").get<double>();
}

}  // namespace jamflow::fits::testing
