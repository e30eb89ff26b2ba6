#pragma once
// Analysis of the study's runs: per group, state point and knob value the seed mean of P*,
// η*, T*, its bias against the group's reference, the per-run statistical error (the engine's
// block-averaging error bar), the validation of that error bar over seeds (χ²/dof), the cost,
// the Pareto front of error against cost, and adaptive stopping against a fixed strain.

#include <filesystem>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "study_plan.hpp"

namespace jamflow::study {

struct Value {
  double mean = 0, err = 0;
};

/// One finished run: a line of runs.csv.
struct RunRecord {
  std::string key, state, status, engine_version;
  double cpu_s = 0, wall_s = 0, particle_steps = 0, strain_sampled = 0, worst_rel_error = 0;
  long long steps = 0;
  std::map<std::string, Value> obs;  ///< P_star, eta_star, T_star, T, Z, collision_rate
  std::string unconverged;           ///< observables flagged `_err_converged: false`, ';'-joined
};

/// Observables of the study and, for the adaptive comparison, those of the engine's stop rule.
inline const std::vector<std::string> study_observables = {"P_star", "eta_star", "T_star"};
inline const std::vector<std::string> recorded_observables = {"P_star", "eta_star", "T_star", "T", "Z",
                                                              "collision_rate"};

/// An output table of the study, filled as a stream and written atomically by commit() (the
/// project's one writer, campaign/atomic_file.hpp): a study killed while analysing leaves the
/// old tables or the new ones, never half of one.
class AtomicText : public std::ostringstream {
 public:
  explicit AtomicText(std::filesystem::path path) : path_(std::move(path)) {}
  void commit();

 private:
  std::filesystem::path path_;
};

/// Writes knobs.csv, errorbars.csv, pareto.csv, adaptive.csv into `dir` and prints a digest.
void analyse(const Plan& plan, const std::map<std::string, RunRecord>& runs, const std::filesystem::path& dir);
/// The adaptive comparison (study_adaptive.cpp): adaptive.csv, adaptive_seeds.csv and its tables.
void analyse_adaptive(const Plan& plan, const std::map<std::string, RunRecord>& runs, const std::filesystem::path& dir,
                      std::ostream& md);

}  // namespace jamflow::study
