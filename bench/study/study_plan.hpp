#pragma once
// The run-time-against-error study of issue 7: which runs it makes. A plan is a list of
// groups; each group varies one knob (Δt, N, transient, sampling length, skin, threads, the
// calibration, the adaptive stop) away from a base run of each reference state point, and
// names the knob value its bias is measured against. Jobs are identified by their resolved
// parameters, so a run shared by two groups (e.g. the Δt = 0.2 base) is made once.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamflow::study {

/// A reference state point of the issue: mono φ = 0.5 e = 0.99, bi φ = 0.80 and 0.84 e = 0.9.
struct StatePoint {
  std::string name;        ///< e.g. "bi_phi0.80_e0.9"
  std::string dispersity;
  double phi, e;
  double rate;             ///< particle-steps per CPU second, for the cost estimate only
};

struct Job {
  std::string key;         ///< hash of the resolved parameters (the run's identity)
  std::string state;       ///< StatePoint::name
  nlohmann::json params;   ///< parameter keys for jamflow::sim::parameters_from_json
  bool alone = false;      ///< threads > 1: run with nothing else running, cost = process CPU
  double estimated_cpu_s = 0;
};

struct Group {
  std::string name;        ///< "dt", "dt_discrete", "N", "transient", "sampling", "skin", ...
  std::string knob;        ///< the parameter key it varies ("dt", "N", "strain_equil", ...)
  /// Bias reference: the group ("" = this one) and knob value whose seed mean is the truth.
  std::string reference_group;
  double reference_value = 0;
  std::vector<std::string> keys;  ///< its jobs (indices into Plan::jobs by key)
  /// Per-state exceptions to reference_value (the mono windows start later, see the plan).
  std::map<std::string, double> reference_by_state = {};
  double reference_for(const std::string& state) const;
};

struct Plan {
  std::string scale;
  std::vector<StatePoint> states;
  std::vector<Job> jobs;   ///< unique by key, most expensive first
  std::vector<Group> groups;
  double adaptive_target = 0;  ///< target_rel_error of the adaptive group
  double strain_equil = 0;     ///< transient of the bidisperse base runs (adaptive and fixed alike)
  double strain_equil_mono = 0;  ///< transient of the mono base runs (T relaxes longer at e = 0.99)
  int N_base = 0;              ///< N of the base runs
  const Job* find(const std::string& key) const;
};

/// "small" (a smoke check, ~1 CPU minute) or "full" (the shipped numbers, ~22 CPU minutes).
/// Throws std::invalid_argument for another name.
Plan make_plan(const std::string& scale);

/// FNV-1a of the canonical JSON dump, 16 hex digits: stable across builds and machines.
std::string job_key(const nlohmann::json& params);

}  // namespace jamflow::study
