// Divergence-law models: reading their data, tying A = 2φ_max, window choice, JSON.
#include "fits/law_models.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fits/fit_result.hpp"
#include "fits/power_law_fit.hpp"
#include "fits/table_numbers.hpp"

namespace jamflow::fits {
namespace {

std::string y_of(const FitRequest& r, const LawModel& m, std::size_t k) {
  return (m.branches.size() == 1 && !r.y.empty()) ? r.y : m.branches[k].y;
}
std::string err_of(const FitRequest& r, const LawModel& m) {
  return m.branches.size() == 1 ? r.err : std::string();
}

// Distinct numeric values of `column` (empty when the column is absent).
std::vector<double> distinct(const Table& t, const std::string& column) {
  std::vector<double> v;
  if (!t.has(column)) return v;
  const std::size_t j = static_cast<std::size_t>(
      std::find(t.columns.begin(), t.columns.end(), column) - t.columns.begin());
  for (const auto& row : t.rows) {
    const auto x = parse_number(row[j]);
    if (!x) continue;
    if (std::none_of(v.begin(), v.end(), [&](double y) { return same_value(*x, y); })) v.push_back(*x);
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::string e_name(const std::string& prefactor, std::optional<double> e) {
  return e ? fmt::format("{}[e={}]", prefactor, *e) : prefactor;
}

}  // namespace

std::optional<LawModel> law_model(const std::string& name) {
  using A = WindowAnchor;
  static const std::vector<LawModel> models = {
      {"P_d", "phi_max", {{"P_star", "A", 1}}, false, A::lowest},             // eq. Pd:eq
      {"eta_d", "phi_max", {{"eta_star", "B", 1}}, false, A::lowest},         // eq. etad:eq
      {"P_J", "phi_J", {{"P_star", "a", 2}}, false, A::highest},       // eq. scaling:P
      {"eta_J", "phi_J", {{"eta_star", "b", 3}}, false, A::highest},   // eq. scaling:eta
      {"power_law", "phi_c", {{"P_star", "c", 1}}, true, A::highest},
      {"P_J+eta_J", "phi_J", {{"P_star", "a", 2}, {"eta_star", "b", 3}}, false, A::highest},
      {"P_d+eta_d", "phi_max", {{"P_star", "A", 1}, {"eta_star", "B", 1}}, false, A::lowest},
  };
  for (const auto& m : models)
    if (m.name == name) return m;
  return std::nullopt;
}

nlohmann::json fit_law(const Table& table, const FitRequest& request, const LawModel& model) {
  DivergenceSpec spec;
  spec.critical = model.critical;
  spec.free_exponent = model.free_exponent;
  std::map<std::string, double> fixed = request.fixed;
  // Several restitutions: the OH laws share φ_J across e (the paper takes φ_J independent
  // of e), each e keeping its own prefactors; φ_max depends on e, so the −1 laws and the
  // free power law need one e at a time.
  std::vector<std::optional<double>> es;
  for (double e : distinct(table, "e")) es.push_back(e);
  if (es.size() <= 1) es = {std::nullopt};
  if (es.size() > 1 && model.critical != "phi_J")
    throw FitInputError(fmt::format("model {}: the table holds {} values of 'e' and {} depends "
                                    "on e; select one with --where e=...", model.name, es.size(),
                                    model.critical));
  std::vector<Series> full;
  for (const auto& e : es) {
    const Table g = e ? table.where("e", fmt::format("{}", *e)) : table;
    // Points at several τ_c* are different curves, not one: refuse to mix them — unless the
    // curve runs along τ_c* itself (x is the τ column, e.g. the plateau P* ~ τ_c*^−4/5).
    const bool along_tau = request.tau_col.empty() || request.tau_col == request.x;
    if (const auto taus = along_tau ? std::vector<double>{} : distinct(g, request.tau_col); taus.size() > 1)
      throw FitInputError(fmt::format("model {}: {}{} values of '{}' in one curve; select one with "
                                      "--where {}=...", model.name, e ? fmt::format("e = {} has ", *e) : "",
                                      taus.size(), request.tau_col, request.tau_col));
    for (std::size_t k = 0; k < model.branches.size(); ++k) {
      const auto& b = model.branches[k];
      Branch br;
      br.prefactor = e_name(b.prefactor, e);
      br.exponent = b.exponent;
      // "A/phi_max" = 2 ties the prefactor to the critical density (the paper's A = 2φ_max).
      const std::string tie_key = b.prefactor + "/" + model.critical;
      if (auto it = request.fixed.find(tie_key); it != request.fixed.end()) {
        br.tie = it->second;
        fixed.erase(tie_key);
        if (fixed.count(b.prefactor))
          throw FitInputError(fmt::format("--fix {} and --fix {} contradict each other", tie_key,
                                          b.prefactor));
      }
      full.push_back(read_series(g, request.x, y_of(request, model, k), err_of(request, model)));
      spec.branches.push_back(br);
    }
  }
  const bool errors_given =
      std::all_of(full.begin(), full.end(), [](const Series& s) { return s.errors_given; });
  // Unknown --fix names are bad input before any window is tried.
  std::vector<std::string> names = {model.critical};
  for (const auto& b : spec.branches)
    if (!b.tie) names.push_back(b.prefactor);
  if (model.free_exponent) names.push_back("x");
  for (const auto& [k, v] : fixed) {
    (void)v;
    if (std::find(names.begin(), names.end(), k) == names.end())
      throw FitInputError(fmt::format("--fix {}: not a free parameter of {} (parameters: {})", k,
                                      model.name, fmt::join(names, ", ")));
  }

  auto fit_in = [&](double lo, double hi) {
    DivergenceSpec s = spec;
    for (std::size_t k = 0; k < s.branches.size(); ++k) s.branches[k].data = restrict(full[k], lo, hi);
    return std::make_pair(s, fit_divergence(s, fixed));
  };

  double lo, hi;
  std::string rule;
  if (request.window) {
    lo = request.window->first, hi = request.window->second;
    rule = "explicit";
  } else {
    std::vector<double> xs;
    for (const auto& s : full) xs.insert(xs.end(), s.x.begin(), s.x.end());
    std::size_t n_free = 1 + (model.free_exponent ? 1 : 0);
    for (const auto& b : spec.branches) n_free += b.tie ? 0 : 1;
    for (const auto& [k, v] : fixed) (void)v, --n_free;
    // A window needs two more points than free parameters: χ² with dof ≥ 2 can judge it.
    const std::size_t min_points = std::max<std::size_t>(n_free + 2, 4);
    const auto choice = choose_window(xs, min_points, model.anchor, [&](double a, double b) -> std::optional<double> {
      try {
        const auto [s, f] = fit_in(a, b);
        (void)s;
        return chi2_p_value(f.solution.chi2, f.solution.dof);
      } catch (const FitInputError&) {
        throw;
      } catch (const FitError&) {
        return std::nullopt;
      }
    });
    lo = choice.lo, hi = choice.hi, rule = choice.rule;
  }
  const auto [used, f] = fit_in(lo, hi);

  nlohmann::json out;
  out["model"] = model.name;
  // Column names live under "columns" for every model: a top-level "x" is power_law's
  // exponent (§6).
  nlohmann::json ys = nlohmann::json::array();
  for (std::size_t k = 0; k < model.branches.size(); ++k) ys.push_back(y_of(request, model, k));
  out["columns"] = {{"x", request.x}, {"y", ys.size() == 1 ? ys[0] : ys}};
  // Also at the top level, except "x" for power_law, where it is the exponent (§6).
  out["y"] = out["columns"]["y"];
  if (!model.free_exponent) out["x"] = request.x;
  add_solution(out, f.names, f.solution,
               decide_error_scaling(f.solution.chi2, f.solution.dof, errors_given), fixed);
  for (const auto& b : used.branches) {
    if (!b.tie) continue;
    // A tied prefactor is reported with the error propagated from the critical density.
    out[b.prefactor] = value_err(*b.tie * f.solution.value[0], *b.tie * out[model.critical]["err"].get<double>());
    out[b.prefactor]["tied"] = fmt::format("{}*{}", *b.tie, model.critical);
  }
  if (es.size() > 1) {
    nlohmann::json by_e = nlohmann::json::array();
    for (std::size_t i = 0; i < es.size(); ++i) {
      nlohmann::json item = {{"e", *es[i]}};
      std::size_t n_e = 0;
      for (std::size_t k = 0; k < model.branches.size(); ++k) {
        const std::string name = e_name(model.branches[k].prefactor, es[i]);
        item[model.branches[k].prefactor] = out[name];
        out.erase(name);
        n_e += used.branches[i * model.branches.size() + k].data.size();
      }
      item["n_points"] = n_e;
      by_e.push_back(item);
    }
    out["by_e"] = by_e;
  }
  std::size_t n = 0;
  nlohmann::json points = nlohmann::json::array();
  for (const auto& b : used.branches) {
    n += b.data.size();
    for (double x : b.data.x) points.push_back(x);
  }
  out["n_points"] = n;
  out["window"] = {lo, hi};
  out["window_selection"] = rule;
  out["points_used"] = points;
  std::size_t skipped = 0;
  for (const auto& s : full) skipped += s.skipped;
  out["rows_skipped"] = skipped;
  return out;
}

std::string law_plot_csv(const LawModel& model, const nlohmann::json& r, int samples) {
  const double crit = r.at(model.critical).at("value").get<double>();
  const double lo = r.at("window").at(0).get<double>();
  const double hi = r.at("window").at(1).get<double>();
  const auto& cols = r.at("columns");
  // One block of rows per e when the fit shared φ_J across several e.
  std::vector<nlohmann::json> blocks;
  if (r.contains("by_e"))
    for (const auto& item : r.at("by_e")) blocks.push_back(item);
  else
    blocks.push_back(r);
  std::string csv = r.contains("by_e") ? "e," : "";
  csv += cols.at("x").get<std::string>();
  for (std::size_t k = 0; k < model.branches.size(); ++k) {
    csv += ',';
    csv += (cols.at("y").is_array() ? cols.at("y").at(k) : cols.at("y")).get<std::string>();
  }
  csv += "\n";
  for (const auto& blk : blocks) {
    for (int i = 0; i < samples; ++i) {
      const double x = lo + (hi - lo) * i / std::max(samples - 1, 1);
      if (r.contains("by_e")) csv += fmt::format("{},", blk.at("e").get<double>());
      csv += fmt::format("{}", x);
      for (const auto& b : model.branches) {
        const double c = blk.at(b.prefactor).at("value").get<double>();
        const double ex = model.free_exponent ? r.at("x").at("value").get<double>() : b.exponent;
        csv += fmt::format(",{}", divergence(x, crit, c, ex));
      }
      csv += "\n";
    }
  }
  return csv;
}

}  // namespace jamflow::fits
