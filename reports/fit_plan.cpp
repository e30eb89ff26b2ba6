#include "reports/fit_plan.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "reports/paper_values.hpp"

namespace jamflow::reports {
namespace {

std::string num(double v) { return fmt::format("{}", v); }

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

// Where the paper sees the −1 forms hold: below φ ≈ 0.83, where P_d*, η_d* start to deviate
// (text of P_eta_poly_e0.1), and above ≈ 0.75 (η_d* holds only near φ_max, P_eta_poly_wide).
constexpr std::pair<double, double> kMinus1Window{0.75, 0.83};
// Where the OH forms can hold below jamming: the last ~0.02 below φ_J ≈ 0.85. At reduced
// scales (τ_c* ≥ 3.5e-5) the OH regime is narrow for e ≥ 0.99 and the plateau (width
// ~τ_c*^{2/5}) blurs it, so no automatic window passes the χ² test; this one still locates φ_J.
constexpr std::pair<double, double> kOHWindow{0.835, 0.85};

FitRecord make(const FigureSpec& spec, const CampaignData& data, std::string name,
               std::string purpose, std::string model,
               std::vector<std::pair<std::string, std::string>> where) {
  FitRecord f;
  f.key = spec.stem + "/" + name;
  f.figure = spec.stem;
  f.purpose = std::move(purpose);
  f.table_file = "tables/" + data.name + ".csv";
  f.where = std::move(where);
  f.request.model = std::move(model);
  return f;
}


}  // namespace

std::optional<double> nearest_below(const std::vector<double>& values, double target,
                                    double limit) {
  std::optional<double> best;
  for (double v : values)
    if (v <= limit && (!best || std::abs(v - target) < std::abs(*best - target))) best = v;
  return best;
}

std::string FitRecord::command() const {
  std::string c = fmt::format("jamflow fit {} --model '{}'", table_file, request.model);
  for (const auto& [k, v] : where) c += fmt::format(" --where {}={}", k, v);
  if (request.x != "phi") c += " --x " + request.x;
  if (!request.y.empty()) c += " --y " + request.y;
  if (!request.err.empty()) c += " --err " + request.err;
  if (request.window)
    c += fmt::format(" --window {}:{}", request.window->first, request.window->second);
  for (const auto& [k, v] : request.fixed) c += fmt::format(" --fix {}={}", k, v);
  if (request.tau_col != "tau_c") c += " --tau-col " + request.tau_col;
  if (request.free_exponents) c += " --free-exponents";
  return c;
}

std::optional<std::pair<double, double>> FitRecord::param(const std::string& name) const {
  if (!result || !result->contains(name)) return std::nullopt;
  const auto& p = (*result)[name];
  if (!p.is_object() || !p.contains("value") || !p["value"].is_number()) return std::nullopt;
  double err = p.contains("err") && p["err"].is_number() ? p["err"].get<double>() : NAN;
  return std::make_pair(p["value"].get<double>(), err);
}

std::vector<FitRecord> plan_fits(const FigureSpec& spec, const CampaignData& data) {
  std::vector<FitRecord> out;
  if (data.name.empty() || data.table.rows.empty() || spec.fits_from != spec.stem) return out;
  const auto taus = distinct_values(data.table, "tau_c");
  if (taus.empty()) return out;
  // The stiffest τ_c* of the campaign is the rigid-limit proxy (DESIGN.md §4).
  const std::string stiff = num(taus.front());

  if (starts_with(spec.stem, "P_eta_poly_e")) {
    out.push_back(make(spec, data, "P_d+eta_d",
                       "phi_max, A, B of the -1 forms at the stiffest tau_c*", "P_d+eta_d",
                       {{"tau_c", stiff}}));
    out.back().fallback_window = kMinus1Window;
    out.push_back(make(spec, data, "P_J+eta_J",
                       "phi_J, a, b of the OH forms at the stiffest tau_c*", "P_J+eta_J",
                       {{"tau_c", stiff}}));
    out.back().fallback_window = kOHWindow;
    out.back().fallback_range_name = "the OH range below phi_J";
    out.push_back(make(spec, data, "crossover",
                       "the crossover phi_x between the -1 and OH regimes at the stiffest tau_c*",
                       "crossover", {{"tau_c", stiff}}));
  } else if (spec.stem == "P_eta_poly_wide") {
    for (double e : distinct_values(data.table, "e"))
      out.push_back(make(spec, data, fmt::format("P_d+eta_d e={}", e),
                         fmt::format("phi_max, A, B over the wide phi range, e = {}", e),
                         "P_d+eta_d", {{"e", num(e)}, {"tau_c", stiff}}));
    for (auto& f : out) f.fallback_window = kMinus1Window;
  } else if (spec.stem == "scale_P_eta") {
    for (const char* y : {"P_star", "eta_star"}) {
      const bool p = std::string(y) == "P_star";
      auto c = make(spec, data, fmt::format("collapse {}", y),
                    fmt::format("phi_J from the collapse of {} with the theory exponents "
                                "({}, 2/5)", y, p ? "4/5" : "6/5"),
                    "collapse", {});
      c.request.y = y;
      out.push_back(c);
      auto f = c;
      f.key += " free";
      f.purpose = fmt::format("collapse of {} with free exponents (theory {}, 2/5)", y,
                              p ? "4/5" : "6/5");
      f.request.free_exponents = true;
      out.push_back(f);
    }
    // Plateau exponents at the φ nearest the paper's φ_J from below, where the plateaus of
    // P_eta_poly_log_e0.9 sit: P* ~ tau_c*^-4/5, eta* ~ tau_c*^-6/5. fits' power law is
    // c (phi_c - x)^-x with phi_c above the data, so it is fitted against x = -tau_c* with
    // phi_c fixed at 0, in a table derived from the campaign's (its rows at that φ plus the
    // column minus_tau_c), written beside it so `jamflow fit` can repeat the fit.
    if (auto phi = nearest_below(distinct_values(data.table, "phi"), kPaperPhiJ, kPaperPhiJ)) {
      fits::Table derived = data.table.where("phi", num(*phi));
      derived.columns.push_back("minus_tau_c");
      for (size_t r = 0; r < derived.rows.size(); ++r)
        derived.rows[r].push_back(num(-cell_number(derived, r, "tau_c").value_or(0)));
      for (const char* y : {"P_star", "eta_star"}) {
        const bool p = std::string(y) == "P_star";
        auto f = make(spec, data, fmt::format("plateau {}", y),
                      fmt::format("plateau exponent of {} against tau_c* at phi = {} (theory {})",
                                  y, *phi, p ? "4/5" : "6/5"),
                      "power_law", {});
        f.table_file = fmt::format("tables/{}.plateau.csv", data.name);
        f.derived = derived;
        f.request.x = "minus_tau_c";
        f.request.tau_col = "minus_tau_c";  // the curve runs along τ_c*: no one-τ_c* guard
        f.request.y = y;
        f.request.fixed["phi_c"] = 0;
        // Every τ_c* point: the automatic window would want more points than τ_c* values.
        f.request.window = std::make_pair(-1.0, 0.0);
        out.push_back(f);
      }
    }
  }
  return out;
}

fits::Table filtered(const fits::Table& table,
                     const std::vector<std::pair<std::string, std::string>>& where) {
  fits::Table t = table;
  for (const auto& [k, v] : where) t = t.where(k, v);
  return t;
}

void run_fits(std::vector<FitRecord>& fits, const fits::Table& table) {
  for (auto& f : fits) {
    const fits::Table rows = filtered(f.derived ? *f.derived : table, f.where);
    try {
      f.result = fits::fit(rows, f.request);
    } catch (const std::exception& e) {  // FitError, or a table the fit cannot read
      f.error = e.what();
    }
    if (f.result || !f.fallback_window || f.request.window) continue;
    f.request.window = f.fallback_window;
    try {
      f.result = fits::fit(rows, f.request);
      f.purpose += fmt::format(" (the automatic window found no acceptable fit: \"{}\"; fitted "
                               "on {} {}:{} instead)", f.error, f.fallback_range_name,
                               f.fallback_window->first, f.fallback_window->second);
      f.error.clear();
    } catch (const std::exception& e) {
      f.error += fmt::format("; on the window {}:{}: {}", f.fallback_window->first,
                             f.fallback_window->second, e.what());
    }
  }
}

nlohmann::json fits_json(const std::vector<FitRecord>& fits) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : fits) {
    nlohmann::json e = {{"figure", f.figure},
                        {"purpose", f.purpose},
                        {"table", f.table_file},
                        {"command", f.command()}};
    if (f.result)
      e["result"] = *f.result;
    else
      e["error"] = f.error;
    j[f.key] = e;
  }
  return j;
}

}  // namespace jamflow::reports
