// Parsing, defaults and validation of the run parameters (DESIGN.md §6 keys). A parameter is
// refused with a ParameterError naming the key and the value as written, before anything runs.

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "sim/contact_law.hpp"
#include "sim/engine.hpp"
#include "sim/measure.hpp"
#include "sim/restitution_calibration.hpp"

namespace jamflow::sim {
namespace {

using nlohmann::json;

[[noreturn]] void refuse(const std::string& key, const json& value, const std::string& reason) {
  throw ParameterError(key, value.dump(), reason);
}

double number(const std::string& key, const json& v) {
  if (!v.is_number()) refuse(key, v, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) refuse(key, v, "expected a finite number");
  return x;
}

long long integer(const std::string& key, const json& v) {
  if (v.is_number_integer()) return v.get<long long>();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 9e15) return static_cast<long long>(x);
  }
  refuse(key, v, "expected an integer");
}

std::string string(const std::string& key, const json& v) {
  if (!v.is_string()) refuse(key, v, "expected a string");
  return v.get<std::string>();
}

std::string one_of(const std::string& key, const json& v, std::initializer_list<const char*> names) {
  const std::string s = string(key, v);
  for (const char* n : names)
    if (s == n) return s;
  std::string list;
  for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  refuse(key, v, "expected one of " + list);
}

std::vector<std::string> measure_list(const json& v) {
  if (!v.is_array()) refuse("measure", v, "expected an array of names, e.g. [\"stress\", \"temperature\"]");
  std::vector<std::string> wanted;
  for (const auto& m : v) {
    if (!m.is_string()) refuse("measure", v, "expected an array of strings");
    const std::string name = m.get<std::string>();
    if (std::find(measure_names.begin(), measure_names.end(), name) == measure_names.end()) {
      std::string list;
      for (const char* n : measure_names) list += (list.empty() ? "" : ", ") + std::string(n);
      refuse("measure", v, fmt::format("unknown measure \"{}\" (known: {})", name, list));
    }
    wanted.push_back(name);
  }
  // Canonical order, no duplicates: the same request written two ways is one run.
  std::vector<std::string> out;
  for (const char* n : measure_names)
    if (std::find(wanted.begin(), wanted.end(), n) != wanted.end()) out.emplace_back(n);
  return out;
}

void apply(Parameters& p, const std::string& key, const json& v) {
  if (key == "N") {
    const long long n = integer(key, v);
    if (n < 2 || n > 100000000) refuse(key, v, "need 2 <= N <= 1e8");
    p.N = static_cast<int>(n);
  } else if (key == "phi") {
    p.phi = number(key, v);
    if (p.phi <= 0 || p.phi >= 1) refuse(key, v, "area fraction must lie in (0, 1)");
  } else if (key == "e") {
    p.e = number(key, v);
    if (p.e <= 0 || p.e > 1) refuse(key, v, "restitution must lie in (0, 1]");
  } else if (key == "tau_c") {
    p.tau_c = number(key, v);
    if (p.tau_c <= 0) refuse(key, v, "tau_c* = t_c gamma_dot must be > 0");
    if (p.tau_c > 1) refuse(key, v, "tau_c* > 1 is beyond the soft-particle model (shear faster than a contact)");
  } else if (key == "dispersity") {
    p.dispersity = one_of(key, v, {"mono", "bi"});
  } else if (key == "size_ratio") {
    p.size_ratio = number(key, v);
    if (p.size_ratio <= 0 || p.size_ratio > 1) refuse(key, v, "small/large diameter must lie in (0, 1]");
  } else if (key == "small_fraction") {
    p.small_fraction = number(key, v);
    if (p.small_fraction < 0 || p.small_fraction > 1) refuse(key, v, "number fraction must lie in [0, 1]");
  } else if (key == "dt") {
    p.dt = number(key, v);
    if (p.dt <= 0) refuse(key, v, "time step must be > 0");
  } else if (key == "skin") {
    p.skin = number(key, v);
    if (p.skin <= 0 || p.skin > 2) refuse(key, v, "Verlet skin must lie in (0, 2] (in sigma0)");
  } else if (key == "restitution_calibration") {
    p.restitution_calibration = one_of(key, v, {"none", "discrete"});
  } else if (key == "threads") {
    const long long t = integer(key, v);
    if (t < 1 || t > 1024) refuse(key, v, "need 1 <= threads <= 1024");
    p.threads = static_cast<int>(t);
  } else if (key == "seed") {
    if (!v.is_number_integer() || (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0))
      refuse(key, v, "expected a non-negative integer");
    p.seed = v.get<std::uint64_t>();
  } else if (key == "initial_temperature") {
    if (v.is_null() || (v.is_string() && v.get<std::string>() == "auto")) {
      p.initial_temperature.reset();
    } else {
      if (!v.is_number()) refuse(key, v, "expected \"auto\" or a number > 0");
      const double t = number(key, v);
      if (t <= 0) refuse(key, v, "expected \"auto\" or a number > 0");
      p.initial_temperature = t;
    }
  } else if (key == "strain_equil") {
    p.strain_equil = number(key, v);
    if (p.strain_equil < 0) refuse(key, v, "strain must be >= 0");
  } else if (key == "strain_sample") {
    p.strain_sample = number(key, v);
    if (p.strain_sample <= 0) refuse(key, v, "sampled strain must be > 0");
  } else if (key == "strain_max") {
    p.strain_max = number(key, v);
    if (p.strain_max <= 0) refuse(key, v, "strain cap must be > 0");
  } else if (key == "target_rel_error") {
    p.target_rel_error = number(key, v);
    if (p.target_rel_error < 0 || p.target_rel_error >= 1) refuse(key, v, "relative error target must lie in [0, 1)");
  } else if (key == "sample_every") {
    const long long s = integer(key, v);
    if (s < 1 || s > 1000000) refuse(key, v, "need 1 <= sample_every <= 1e6");
    p.sample_every = static_cast<int>(s);
  } else if (key == "measure") {
    p.measure = measure_list(v);
  } else if (key == "predecessor") {
    p.predecessor = string(key, v);
  } else {
    // "Did you mean": the known key sharing the longest prefix.
    std::string best;
    std::size_t best_len = 0;
    for (const auto& k : parameter_keys()) {
      std::size_t n = 0;
      while (n < k.size() && n < key.size() && std::tolower(k[n]) == std::tolower(key[n])) ++n;
      if (n > best_len) best_len = n, best = k;
    }
    throw ParameterError(key, v.dump(),
                         best_len >= 2 ? fmt::format("unknown parameter key (did you mean \"{}\"?)", best)
                                       : std::string("unknown parameter key"));
  }
}

/// Checks that need several keys at once.
void validate_together(const Parameters& p) {
  const double zeta = damping_from_restitution(p.e);
  const double t_c = contact_time(zeta);
  if (p.dt >= t_c / 5)
    throw ParameterError("dt", fmt::format("{}", p.dt),
                         fmt::format("time step must be below t_c/5 = {:.4g} (t_c = {:.4g} at e = {})", t_c / 5, t_c, p.e));
  // Without calibration, for e → 1 the first-order dissipation error of the step exceeds
  // 1 − e (restitution_vs_dt: ē = 1.00012 at e = 0.9999, Δt = 0.3): such a run heats where it
  // should dissipate, and its T* means nothing. Refused rather than warned: nothing of it is usable.
  // Checked only for Δt ≥ t_c/50: below, the dissipation error is < 0.4 % of 1 − e and the elastic
  // error ~1e-7 (tests/sim), and a collision of > 50 steps over 2048 phases would cost seconds
  // (the campaign validator checks keys against a base with e = 0.001, Δt = 1e-4).
  // And only for e ≥ 0.99: the step shifts the mean restitution by at most ~1.5e-3 at any
  // admissible Δt (restitution_vs_dt, e = 0.1 … 0.9999), so below 0.99 it cannot reach 1, and a
  // heavily damped collision (e → 0) takes up to its step cap per phase: validating a campaign
  // with e = 0.001 took minutes.
  if (p.restitution_calibration == "none" && p.e >= 0.99 && p.e < 1 && p.dt >= t_c / 50) {
    const double mean_e = uncalibrated_mean_restitution(p.e, p.dt);
    if (mean_e >= 1)
      throw ParameterError("dt", fmt::format("{}", p.dt),
                           fmt::format("at e = {} and dt = {} the step's restitution averaged over contact start "
                                       "phases is {:.7f} >= 1 (collisions gain energy on average); lower dt or "
                                       "set restitution_calibration \"discrete\"",
                                       p.e, p.dt, mean_e));
  }
  if (p.target_rel_error > 0 && p.strain_max < p.strain_sample)
    throw ParameterError("strain_max", fmt::format("{}", p.strain_max),
                         fmt::format("strain cap must be >= strain_sample = {}", p.strain_sample));
  const Derived d = derive(p);
  const double sigma_max = 1.0;
  if (d.L < 2.0 * (sigma_max + p.skin) + 1e-9)
    throw ParameterError("N", fmt::format("{}", p.N),
                         fmt::format("box side L = {:.4g} at phi = {} is too small for the contact range "
                                     "plus skin ({}); raise N", d.L, p.phi, sigma_max + p.skin));
}

}  // namespace

const std::vector<std::string>& parameter_keys() {
  static const std::vector<std::string> keys = {
      "N", "phi", "e", "tau_c", "dispersity", "size_ratio", "small_fraction",
      "dt", "skin", "restitution_calibration", "threads",
      "seed", "initial_temperature", "strain_equil", "strain_sample", "strain_max",
      "target_rel_error", "sample_every", "measure", "predecessor"};
  return keys;
}

Parameters parameters_from_json(const nlohmann::json& j, const Parameters& base) {
  if (!j.is_object()) throw ParameterError("(parameters)", j.dump(), "expected a JSON object of parameter keys");
  Parameters p = base;
  for (const auto& [key, value] : j.items()) apply(p, key, value);
  validate_together(p);
  return p;
}

nlohmann::json parameters_to_json(const Parameters& p) {
  json j = {{"N", p.N},
            {"phi", p.phi},
            {"e", p.e},
            {"tau_c", p.tau_c},
            {"dispersity", p.dispersity},
            {"size_ratio", p.size_ratio},
            {"small_fraction", p.small_fraction},
            {"dt", p.dt},
            {"skin", p.skin},
            {"restitution_calibration", p.restitution_calibration},
            {"threads", p.threads},
            {"seed", p.seed},
            {"strain_equil", p.strain_equil},
            {"strain_sample", p.strain_sample},
            {"strain_max", p.strain_max},
            {"target_rel_error", p.target_rel_error},
            {"sample_every", p.sample_every},
            {"measure", p.measure}};
  if (p.initial_temperature)
    j["initial_temperature"] = *p.initial_temperature;
  else
    j["initial_temperature"] = "auto";
  if (!p.predecessor.empty()) j["predecessor"] = p.predecessor;
  return j;
}

}  // namespace jamflow::sim
