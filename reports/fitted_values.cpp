#include "reports/fitted_values.hpp"

#include <fmt/core.h>

#include <cmath>

#include "reports/paper_values.hpp"

namespace jamflow::reports {

const char* const kEtaNormalisationNote =
    "eta* is normalised with the number-mean diameter and rho = n m / phi (DESIGN.md section 2); "
    "the paper does not state its normalisation for the bidisperse system, so the eta_d and "
    "eta_J prefactors (B, b) may differ from the paper's by a constant factor.";

std::optional<double> FittedValue::deviation() const {
  if (!value || !err || !paper || !(*err > 0)) return std::nullopt;
  return (*value - *paper) / *err;
}

namespace {

std::string opt(const std::optional<double>& v, const char* f = "{:.4g}") {
  return v ? fmt::format(fmt::runtime(f), *v) : "";
}

void add(std::vector<FittedValue>& out, const FitRecord& f, const std::string& param,
         const std::string& quantity, std::optional<double> e, std::optional<double> paper) {
  FittedValue v;
  v.quantity = quantity;
  v.e = e;
  v.fit_key = f.key;
  v.paper = paper;
  if (auto p = f.param(param)) {
    v.value = p->first;
    if (std::isfinite(p->second)) v.err = p->second;
  } else {
    v.missing = f.result ? "no parameter " + param : f.error;
  }
  out.push_back(v);
}

}  // namespace

std::vector<FittedValue> fitted_values(const std::vector<FitRecord>& fits) {
  std::vector<FittedValue> out;
  for (const auto& f : fits) {
    const std::string name = f.key.substr(f.key.find('/') + 1);
    std::optional<double> e;
    if (f.figure.rfind("P_eta_poly_e", 0) == 0) e = std::stod(f.figure.substr(12));
    if (f.figure == "scale_P_eta") e = 0.9;
    if (name.rfind("P_d+eta_d e=", 0) == 0) e = std::stod(name.substr(12));
    const auto pv = e ? paper_values(*e) : std::nullopt;
    auto pval = [&](double PaperValues::*m) { return pv ? std::optional<double>(*pv.*m) : std::nullopt; };
    if (name.rfind("P_d+eta_d", 0) == 0) {
      // P_eta_poly_wide's caption uses φ_max = 0.841 and B = 7.0 for both e.
      const bool wide = f.figure == "P_eta_poly_wide";
      add(out, f, "phi_max", "phi_max", e, wide ? 0.841 : pval(&PaperValues::phi_max));
      add(out, f, "A", "A (P_d prefactor; paper 2 phi_max)", e,
          wide ? 2 * 0.841 : (pv ? std::optional<double>(pv->A()) : std::nullopt));
      add(out, f, "B", "B (eta_d prefactor)", e, wide ? 7.0 : pval(&PaperValues::B));
    } else if (name == "P_J+eta_J") {
      add(out, f, "phi_J", "phi_J", e, pval(&PaperValues::phi_J));
      add(out, f, "a", "a (P_J prefactor)", e, pval(&PaperValues::a));
      add(out, f, "b", "b (eta_J prefactor)", e, pval(&PaperValues::b));
    } else if (name == "crossover") {
      add(out, f, "phi_cross", "phi_x (crossover -1 -> OH)", e, std::nullopt);
    } else if (name.rfind("collapse", 0) == 0) {
      const bool p = name.find("P_star") != std::string::npos;
      const std::string y = p ? "P*" : "eta*";
      const std::string how =
          f.request.free_exponents ? " (free exponents)" : " (exponents 4/5 or 6/5, 2/5)";
      add(out, f, "phi_J", "phi_J from the collapse of " + y + how, e, kPaperPhiJ);
      if (f.request.free_exponents) {
        add(out, f, "y_exponent", "collapse exponent of " + y, e,
            p ? kPlateauExponentP : kPlateauExponentEta);
        add(out, f, "x_exponent", "collapse abscissa exponent (" + y + ")", e, kCollapseXExponent);
      }
    } else if (name.rfind("plateau", 0) == 0) {
      const bool p = name.find("P_star") != std::string::npos;
      add(out, f, "x", std::string("plateau exponent of ") + (p ? "P*" : "eta*") + " vs tau_c*",
          e, p ? kPlateauExponentP : kPlateauExponentEta);
    }
  }
  return out;
}

std::string fitted_values_markdown(const std::vector<FittedValue>& values) {
  std::string s =
      "| quantity | e | ours | ± err | paper | (ours − paper)/err | fit |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const auto& v : values)
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", v.quantity, opt(v.e, "{:g}"),
                     v.value ? opt(v.value) : "missing: " + v.missing, opt(v.err, "{:.2g}"),
                     opt(v.paper, "{:g}"), opt(v.deviation(), "{:+.1f}"), v.fit_key);
  return s;
}

std::string fitted_values_csv(const std::vector<FittedValue>& values) {
  std::string s = "quantity,e,fit,value,err,paper,deviation_sigma,missing\n";
  auto c = [](const std::optional<double>& v) { return v ? fmt::format("{}", *v) : ""; };
  auto q = [](const std::string& t) {
    std::string r = "\"";
    for (char ch : t) r += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return r + "\"";
  };
  for (const auto& v : values)
    s += fmt::format("{},{},{},{},{},{},{},{}\n", q(v.quantity), c(v.e), q(v.fit_key), c(v.value),
                     c(v.err), c(v.paper), c(v.deviation()), q(v.missing));
  return s;
}

}  // namespace jamflow::reports
