#pragma once
// The public surface of jamflow's embedded engine: 2D frictionless soft disks, linear
// spring-dashpot contacts, Lees–Edwards shear (DESIGN.md §1–2, paper section 3.1).
// Everything else in sim/ is internal to the engine. sim knows nothing of campaigns.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamflow::sim {

/// Every parameter that can change a result bit (DESIGN.md §6 keys). A run's identity is the
/// hash of parameters_to_json() of this struct.
struct Parameters {
  // physics
  int N = 512;
  double phi = 0.80;            ///< area fraction φ
  double e = 0.9;               ///< restitution e
  double tau_c = 1.11e-3;       ///< τ_c* = t_c γ̇
  std::string dispersity = "bi";  ///< "mono" | "bi"
  double size_ratio = 0.5;      ///< small/large diameter ("bi" only)
  double small_fraction = 0.8;  ///< number fraction of small disks ("bi" only)
  // numerics
  double dt = 0.2;              ///< time step in sqrt(m/k)
  double skin = 0.2;            ///< Verlet-list skin in σ0
  std::string restitution_calibration = "none";  ///< "none" | "discrete"
  int threads = 1;
  // protocol
  std::uint64_t seed = 1;
  std::optional<double> initial_temperature;  ///< unset = "auto" (the engine's estimate)
  double strain_equil = 2.0;    ///< sheared transient discarded before sampling
  double strain_sample = 5.0;   ///< sampled strain (minimum, when adaptive)
  double strain_max = 50.0;     ///< cap on sampled strain when target_rel_error > 0
  double target_rel_error = 0;  ///< 0 = fixed strain_sample; > 0 = sample until reached
  int sample_every = 10;
  std::vector<std::string> measure = {"stress", "temperature", "contacts", "collisions"};
  std::string predecessor;      ///< continuation protocol: id of the run this one starts from
};

/// A parameter that is unknown, of the wrong type or out of range.
struct ParameterError : std::runtime_error {
  ParameterError(std::string key, std::string value, const std::string& reason)
      : std::runtime_error(key + " = " + value + ": " + reason),
        key(std::move(key)), value(std::move(value)) {}
  std::string key;    ///< e.g. "phi"
  std::string value;  ///< the offending value as written, e.g. "1.2"
};

/// Names of every parameter key accepted by parameters_from_json (for "did you mean").
const std::vector<std::string>& parameter_keys();

/// Applies the keys of `j` on top of `base` and validates the result. Throws ParameterError
/// for the first problem found (unknown key, wrong type, out-of-range physics, dt >= t_c/5 …).
Parameters parameters_from_json(const nlohmann::json& j, const Parameters& base = {});

/// Fully resolved parameters: every key, defaults included (initial_temperature "auto"
/// when unset, predecessor omitted when empty).
nlohmann::json parameters_to_json(const Parameters& p);

/// Quantities derived from the parameters (DESIGN.md §1).
struct Derived {
  double zeta;        ///< dashpot ζ from e (or calibrated to the discrete restitution)
  double t_c;         ///< contact duration
  double gamma_dot;   ///< shear rate γ̇ = τ_c*/t_c
  double L;           ///< box side
  int N_small;        ///< number of small disks
};
Derived derive(const Parameters& p);

/// The engine's numerical revision: bump it with every change that alters result bits (the
/// contact law, the integrator, the summation order, the preparation protocol).
/// Revision 2: Lees–Edwards image codes span s_x = −2 … 2 (contacts across the sheared
/// boundary at large offsets were lost in revision 1).
/// Revision 3: blocking errors with a plateau test and `<obs>_err_converged` flags (errors,
/// adaptive-stop trajectories change; fixed-strain means do not); restitution calibration
/// "discrete" over 2048 start phases; uncalibrated runs with a discrete restitution ≥ 1 refused.
/// Revision 4: the adaptive stop may stop on an unconverged (conservative) error once every
/// prefix of the series spans ≥ 32 τ_int, and compares the prefix-averaged error with the
/// target (block_average.hpp): runs with target_rel_error > 0 stop elsewhere; fixed-strain
/// runs are unchanged.
/// Revision 5: the adaptive stop's span test uses Wolff's Γ-method τ_int (automatic window,
/// bias-corrected) with a span of ≥ 30 at every prefix of the last doubling (was ≥ 32 of the
/// conservative blocking τ_int, or a converged blocking error), and refuses a τ_int that grew
/// by more than 1.6× over that doubling; the error compared with the target is still the
/// prefix-averaged reported one (block_average.hpp; README "Adaptive stop against a fixed
/// strain"): adaptive runs stop earlier (AR(1): 0.6–0.7× revision 4's length); fixed-strain
/// runs keep their bits (the stop rule is not called when target_rel_error = 0).
/// Revision 6: overlap removal by FIRE instead of gradient descent (overlap_removal.hpp):
/// 300–1100 force evaluations instead of 10 000–17 000 below jamming, lower energies above
/// it; every prepared state, so every result, changes.
/// Revision 7: threaded runs sum each particle's force on the thread that owns it, in the
/// serial order (pair_forces_owned): a run on T > 1 threads now follows the one-thread
/// trajectory bit for bit (its virial sums equal to round-off), where before its force sums
/// were cut into per-thread chunks; one-thread runs keep revision 6's bits.
/// Revision 8: the virial is summed per 64-particle segment of each pair's i, the segments
/// folded in order (thread_split.hpp), on one thread as on many: every thread count now gives
/// the same bits, the virial's included, and the threads' split of the particles is free to
/// follow their measured speed (no bit depends on it). The stress means change in their last
/// bits; kinetic observables do not.
inline constexpr int engine_revision = 8;

/// Engine version recorded in every run (outside the run's hash); a different value marks a
/// run "stale". It names the revision, not the git commit, so unrelated commits keep runs.
std::string engine_version();

/// Files of one run. Empty paths mean "do not write it".
struct RunFiles {
  std::filesystem::path checkpoint;       ///< newest checkpoint (e.g. runs/<id>/checkpoint.h5)
  std::filesystem::path checkpoint_prev;  ///< the one before (rotation; fallback if newest corrupt)
  std::filesystem::path result;           ///< result.h5, written atomically when the run ends
  std::filesystem::path initial_state;    ///< continuation: a predecessor's result.h5 final state
};

struct Progress {
  std::string stage;     ///< "prepare" | "equilibrate" | "sample"
  long long step;
  double strain;         ///< strain since shear started
  double strain_target;  ///< strain at which the run is expected to end
  double particle_steps_per_s;
};

struct RunOptions {
  RunFiles files;
  double checkpoint_interval_s = 600;  ///< wall seconds between periodic checkpoints
  /// Polled by the engine; when it becomes nonzero the run writes a checkpoint and returns
  /// RunStatus::interrupted (the value is the signal number).
  const std::atomic<int>* stop_signal = nullptr;
  std::function<void(const Progress&)> on_progress;  ///< called about once per second
};

enum class RunStatus { done, failed, interrupted };

struct RunOutcome {
  RunStatus status;
  /// Exactly what `jamflow sim` prints (DESIGN.md §6): parameters, zeta, t_c, gamma_dot,
  /// each observable as {"mean", "err"}, steps, strain, wall_s, cpu_s, particle_steps_per_s,
  /// status ("done" | "failed") and, when failed, failure {step, particle, quantity, value}.
  /// Empty when interrupted.
  nlohmann::json summary;
};

/// Runs one simulation. If files.checkpoint (or, when that is unreadable,
/// files.checkpoint_prev) exists, continues from it bit-exactly.
RunOutcome run(const Parameters& p, const RunOptions& options = {});

/// What reports read back from a run's result.h5 (profiles and snapshots).
struct VelocityProfile {
  std::vector<double> y, u, u_err;  ///< bin centres (y from the box centre), mean x-velocity
};
struct Snapshot {
  double strain;
  std::vector<double> x, y, diameter;
};
struct ResultData {
  nlohmann::json parameters;
  std::optional<VelocityProfile> profile;
  std::vector<Snapshot> snapshots;
  double L = 0;
};
/// Throws std::runtime_error if the file is unreadable.
ResultData read_result(const std::filesystem::path& result_h5);

}  // namespace jamflow::sim
