#include "reports/theory_curves.hpp"

#include <fmt/core.h>

#include <cmath>

#include "fits/theory.hpp"

namespace jamflow::reports {
namespace {

namespace th = jamflow::fits::theory;

std::optional<double> param(const CurveParams& p, const std::string& k) {
  auto it = p.find(k);
  if (it == p.end()) return std::nullopt;
  return it->second;
}

std::optional<double> finite(double v) {
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> theory_value(const std::string& name, double phi, double e,
                                   const CurveParams& p) {
  if (phi <= 0 || phi >= 1) return std::nullopt;
  // η*_L, η*_K and the temperatures built on them diverge at φ_η (eq. eta:eq): stop short.
  const bool past_eta = phi >= th::phi_eta - 1e-3;
  if (name == "P_Q") return finite(th::P_Q_star(phi));
  if (name == "P4") return finite(th::P4_star(phi));
  if (name == "P4_inelastic") return finite(th::P4_star_inelastic(phi, e));
  if (name == "eta_E") return finite(th::eta_E_star(phi));
  if (name == "T_E") return finite(th::T_E_star(phi));
  if (name == "unity") return 1.0;
  if (past_eta && (name == "eta_L" || name == "eta_K" || name == "T_K" || name == "T_L" ||
                   name == "eta_L/E" || name == "eta_K/E" || name == "T_K/E" || name == "T_L/E"))
    return std::nullopt;
  if (name == "eta_L") return finite(th::eta_L_star(phi));
  if (name == "eta_K") return finite(th::eta_K_star(phi));
  if (name == "T_K") return finite(th::T_K_star(phi));
  if (name == "T_L") return finite(th::T_L_star(phi));
  if (name == "eta_L/E") return finite(th::eta_L_star(phi) / th::eta_E_star(phi));
  if (name == "eta_K/E") return finite(th::eta_K_star(phi) / th::eta_E_star(phi));
  if (name == "T_K/E") return finite(th::T_K_star(phi) / th::T_E_star(phi));
  if (name == "T_L/E") return finite(th::T_L_star(phi) / th::T_E_star(phi));
  if (name == "P_d" || name == "eta_d") {
    auto pm = param(p, "phi_max");
    auto k = param(p, name == "P_d" ? "A" : "B");
    if (!pm || !k || phi >= *pm - 1e-4) return std::nullopt;
    return finite(name == "P_d" ? th::P_d_star(phi, *pm, *k) : th::eta_d_star(phi, *pm, *k));
  }
  if (name == "P_J" || name == "eta_J") {
    auto pj = param(p, "phi_J");
    auto k = param(p, name == "P_J" ? "a" : "b");
    if (!pj || !k || phi >= *pj - 1e-4) return std::nullopt;
    return finite(name == "P_J" ? th::P_J_star(phi, *pj, *k) : th::eta_J_star(phi, *pj, *k));
  }
  if (name == "tau_omega_0.01") return 0.01;
  return std::nullopt;
}

std::string curve_label(const std::string& name, const CurveParams& p, double e) {
  auto v = [&](const char* k) { return p.count(k) ? fmt::format("{:.4g}", p.at(k)) : "?"; };
  if (name == "P_d") return fmt::format("P_d* (phi_max={}, A={})", v("phi_max"), v("A"));
  if (name == "eta_d") return fmt::format("eta_d* (phi_max={}, B={})", v("phi_max"), v("B"));
  if (name == "P_J") return fmt::format("P_J* (phi_J={}, a={})", v("phi_J"), v("a"));
  if (name == "eta_J") return fmt::format("eta_J* (phi_J={}, b={})", v("phi_J"), v("b"));
  if (name == "P4_inelastic") return fmt::format("(1+e) phi g4, e={:g}", e);
  if (name == "unity") return "1";
  if (name == "tau_omega_0.01") return "tau_omega* = 0.01";
  if (name.find('/') != std::string::npos)  // ratios such as eta_L/E
    return name.substr(0, name.find('/')) + "*/" + name.substr(0, 1) + "_E*";
  return name + "*";
}

std::vector<double> phi_samples(double lo, double hi, int samples) {
  std::vector<double> v;
  if (samples < 2 || hi <= lo) return v;
  for (int i = 0; i < samples; ++i) v.push_back(lo + (hi - lo) * i / (samples - 1));
  return v;
}

}  // namespace jamflow::reports
