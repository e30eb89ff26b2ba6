#include "study_plan.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

#include "sim/engine.hpp"

namespace jamflow::study {

namespace {

/// Sizes of one scale. "full" is what fits the CPU budget of the study on the shared
/// 2-core machine (~22 CPU minutes); "small" exercises every code path in about a minute.
struct Scale {
  int N_base;                       ///< N of the base runs and of the Δt reference
  double equil, sample;             ///< strains of the base runs (and of the Δt reference)
  int seeds;                        ///< seeds of the base, Δt and calibration runs
  std::vector<std::pair<int, int>> N_seeds;  ///< finite-size scan: (N, seeds) at Δt = 0.2
  /// Mono seeds of the finite-size scan where they differ from N_seeds (seeds 1..n: the first
  /// N_seeds of them are the same runs, so adding seeds only adds runs). At strain 12 + 64 mono
  /// T*'s χ²/dof in the N scan was 2.02 on 13 dof, from N = 256 (8 seeds, 11.5 on 7 dof) and
  /// N = 8000 (2 seeds 3.5σ apart in T*, 3.9σ in P*, 1 dof): more seeds there tell chance from
  /// bars too small at those N (N = 256 runs cost ~0.9 CPU s, N = 8000 ~30). With 16 and 10:
  /// T* 0.92 on 15 dof at 256, 1.77 on 9 at 8000, 1.12 on 29 pooled; at N = 8000 the 8 new seeds
  /// alone give 0.41 (T*) and 0.47 (P*) on 7 dof, the excess is seed 1's T* (2.9σ from them) and
  /// seed 2's P* (4.0σ), both reproduced bit for bit: rare excursions, not bars small throughout.
  std::map<int, int> N_seeds_mono;
  std::vector<double> equils;       ///< transient scan (sampled strain `transient_sample`)
  double transient_sample;
  int transient_seeds;
  std::vector<double> samples;      ///< sampling-length scan (transient `equil`)
  int sampling_seeds;
  std::vector<double> skins;
  double skin_sample;
  int skin_seeds;
  int threads_N;                    ///< threads scan: bi φ = 0.80 only
  double threads_equil, threads_sample;
  double adaptive_target, adaptive_max;
  int adaptive_seeds;
  /// Transient at mono e = 0.99 of every group built on the base runs (Δt, calibration, N,
  /// sampling, skin, windows, adaptive and its fixed runs): T relaxes from ~4 % above its steady
  /// value and swings by ±4 % from seed to seed over strain 2–8 before it settles by ~10
  /// (bench/study/correlation), so `equil` would leave that in the sampled series: mono T*'s bars
  /// were 3–5.5× too small at strain 8 with it, 1.3–3.5× with this (the rest is the length, strain
  /// 8 = 2–6 τ_int). The transient scan sets its own; the τ_c* = 1.11e-4 scan takes it at mono. Then the
  /// fixed sampled strains the adaptive runs are compared with (the longest gives the c of
  /// error ≈ c / √strain: the strain-4 and -8 sampling runs are too short for mono T's τ_int ≈ 2).
  double equil_mono;
  /// Sampled strain of the mono base runs of the Δt, calibration, N and τ_c* = 1.11e-4 groups (their Δt = 0.02
  /// and N = 20000 references alike). Mono T*'s χ²/dof in the Δt / calibrated Δt / N scans
  /// (12 / 8 / 13 dof) fell with it: 8.6 / 1.6 / 6.8 at strain 8, 3.4 / 2.25 / 2.9 at 16,
  /// 1.69 / 1.00 / 1.91 at 32, 1.33 / 0.86 / 2.02 at 64 (15–46 τ_int of T): right at N = 2401
  /// from 64 on; the N scan's 2.02 was N = 256 and the 2 seeds of N = 8000 (see N_seeds_mono). The strain-64 Δt =
  /// 0.2 runs are adaptive_fixed's. The sampling, skin, windows and adaptive groups set their own.
  double sample_mono;
  std::vector<double> adaptive_fixed;
  /// τ_c* = 1.11e-4 Δt scan: the base runs' protocol (equil_of, sample_of: bi strain 2 + 8, mono
  /// 12 + 64) at N = stiff_N. Shorter sampling failed χ² over seeds (bi 1 + 2: P* 11.5 on 4 dof;
  /// mono strain 2, ~1 τ_int of T: T* 30.5), so its Δt biases were hints, not measurements.
  int stiff_N;
  /// Seeds of that scan: bi, and mono, which needs more to tell its slow mode of T (seeds that
  /// stay ~±2 % apart for the whole strain 64 at Δt = 0.2) from bars too small; README, "Δt and
  /// the calibration".
  int stiff_seeds;
  int stiff_seeds_mono;
  std::vector<std::string> stiff_states;
  /// One trajectory (seed 1) cut into consecutive windows of `window_sample`: the runs replay it
  /// with growing strain_equil, so their scatter is the trajectory's own, free of seed memory.
  /// The starts are those of the bidisperse trajectory; at mono they are shifted by
  /// equil_mono − equil, so the first window starts where the base runs' sampling does.
  std::vector<double> window_starts;
  double window_sample;
  std::vector<std::string> window_states;
};

Scale scale_named(const std::string& name) {
  if (name == "small")
    return {256, 0.5, 1.0, 2, {{128, 2}, {256, 2}, {512, 2}}, {}, {0, 0.5}, 1.0, 2, {0.5, 1.0}, 3,
            {0.2, 0.4}, 0.5, 1, 1024, 0.2, 0.5, 0.05, 4, 2, 0.5, 1.0, {1.0, 2.0}, 128, 1, 1, {"bi_phi0.80_e0.9"},
            {0.5, 1.5}, 1.0, {"mono_phi0.50_e0.99"}};
  if (name == "full")
    return {2401, 2.0, 8.0, 3, {{256, 8}, {1024, 4}, {2401, 3}, {8000, 2}, {20000, 1}}, {{256, 16}, {8000, 10}},
            {0, 0.5, 1, 2, 4}, 4.0, 3, {0.5, 1, 2, 4, 8}, 6, {0.1, 0.2, 0.3, 0.5}, 4.0, 2,
            20000, 1.0, 2.0, 0.01, 250.0, 6, 12.0, 64.0, {16.0, 64.0}, 512, 4, 8, {"mono_phi0.50_e0.99", "bi_phi0.80_e0.9"},
            {2, 10, 18, 26, 34, 42}, 8.0, {"mono_phi0.50_e0.99", "bi_phi0.80_e0.9"}};
  throw std::invalid_argument("scale must be small or full, not " + name);
}

// Single-core CPU-time rates measured by bench_engine (README "Speed", N = 2401, revision 2).
const std::vector<StatePoint> state_points = {
    {"mono_phi0.50_e0.99", "mono", 0.50, 0.99, 1.26e8},
    {"bi_phi0.80_e0.9", "bi", 0.80, 0.9, 1.1e8},
    {"bi_phi0.84_e0.9", "bi", 0.84, 0.9, 3.6e7},
};

constexpr double tau_c_main = 1.11e-3, tau_c_stiff = 1.11e-4;

struct Builder {
  Plan plan;
  std::map<std::string, std::size_t> index;

  /// Adds (or reuses) the job and files it under `group`.
  void add(Group& group, const StatePoint& s, nlohmann::json params) {
    params["dispersity"] = s.dispersity;
    params["phi"] = s.phi;
    params["e"] = s.e;
    // An adaptive run's stop, hence its result, depends on the engine revision's stop rule
    // (revisions 4 and 5 changed it, fixed-strain bits did not): its key names the revision, so
    // runs.csv keeps each revision's adaptive lines apart and a new rule is measured afresh.
    // Revision 6 (the preparation by FIRE) changed every run's bits but not the steady state
    // (README "Preparation by FIRE"): fixed-strain keys do not name it, so the stored runs of
    // earlier revisions stay usable; each line of runs.csv records its engine_version.
    nlohmann::json identity = params;
    if (params.value("target_rel_error", 0.0) > 0 && sim::engine_revision >= 5) identity["engine_revision"] = sim::engine_revision;
    const std::string key = job_key(identity);
    group.keys.push_back(key);
    if (index.count(key)) return;
    // Validate now: a plan with a refused point fails before any CPU is spent.
    const sim::Parameters p = sim::parameters_from_json(params);
    const sim::Derived d = sim::derive(p);
    const double strain = p.strain_equil + (p.target_rel_error > 0 ? 0.5 * p.strain_max : p.strain_sample);
    const double steps = strain / (d.gamma_dot * p.dt) + 100 / p.dt;  // + the elastic preparation
    Job job{key, s.name, params, p.threads > 1, p.N * steps / s.rate};
    index[key] = plan.jobs.size();
    plan.jobs.push_back(std::move(job));
  }
};

/// Transient of the base runs of state point `s` (see Scale::equil_mono).
double equil_of(const Scale& sc, const StatePoint& s) { return s.dispersity == "mono" ? sc.equil_mono : sc.equil; }
/// Sampled strain of the base runs of state point `s` (see Scale::sample_mono).
double sample_of(const Scale& sc, const StatePoint& s) { return s.dispersity == "mono" ? sc.sample_mono : sc.sample; }

nlohmann::json base_params(const Scale& sc, const StatePoint& s, int seed) {
  return {{"N", sc.N_base}, {"tau_c", tau_c_main}, {"dt", 0.2}, {"skin", 0.2},
          {"restitution_calibration", "none"}, {"threads", 1}, {"seed", seed},
          {"strain_equil", equil_of(sc, s)}, {"strain_sample", sample_of(sc, s)}};
}

}  // namespace

std::string job_key(const nlohmann::json& params) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : params.dump()) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double Group::reference_for(const std::string& state) const {
  auto it = reference_by_state.find(state);
  return it == reference_by_state.end() ? reference_value : it->second;
}

const Job* Plan::find(const std::string& key) const {
  for (const Job& j : jobs)
    if (j.key == key) return &j;
  return nullptr;
}

Plan make_plan(const std::string& scale) {
  const Scale sc = scale_named(scale);
  Builder b;
  b.plan.scale = scale;
  b.plan.states = state_points;
  b.plan.adaptive_target = sc.adaptive_target;
  b.plan.strain_equil = sc.equil;
  b.plan.strain_equil_mono = sc.equil_mono;
  b.plan.N_base = sc.N_base;
  Group dt{"dt", "dt", "", 0.02, {}}, dt_discrete{"dt_discrete", "dt", "dt", 0.02, {}};
  Group N{"N", "N", "", static_cast<double>(sc.N_seeds.back().first), {}};
  Group transient{"transient", "strain_equil", "", sc.equils.back(), {}};
  Group sampling{"sampling", "strain_sample", "", sc.samples.back(), {}};
  Group skin{"skin", "skin", "", 0.2, {}}, threads{"threads", "threads", "", 1, {}};
  // The adaptive runs' bias is against the longest fixed sampling of the same transient.
  Group adaptive{"adaptive", "target_rel_error", "adaptive_fixed", sc.adaptive_fixed.back(), {}};
  Group adaptive_fixed{"adaptive_fixed", "strain_sample", "", sc.adaptive_fixed.back(), {}};
  Group stiff{"stiff_dt", "dt", "", 0.02, {}};
  Group windows{"windows", "strain_equil", "", sc.window_starts.back(), {}};
  for (const StatePoint& s : state_points) {
    for (int seed = 1; seed <= sc.seeds; ++seed) {
      for (const double v : {0.02, 0.05, 0.1, 0.2, 0.3, 0.4}) {
        auto p = base_params(sc, s, seed);
        p["dt"] = v;
        b.add(dt, s, p);
      }
      for (const double v : {0.1, 0.2, 0.3, 0.4}) {
        auto p = base_params(sc, s, seed);
        p["dt"] = v;
        p["restitution_calibration"] = "discrete";
        b.add(dt_discrete, s, p);
      }
    }
    for (const auto& [n, n_seeds] : sc.N_seeds) {
      const auto mono = sc.N_seeds_mono.find(n);
      const int seeds = s.dispersity == "mono" && mono != sc.N_seeds_mono.end() ? mono->second : n_seeds;
      for (int seed = 1; seed <= seeds; ++seed) {
        auto p = base_params(sc, s, seed);
        p["N"] = n;
        b.add(N, s, p);
      }
    }
    for (int seed = 1; seed <= sc.transient_seeds; ++seed)
      for (const double v : sc.equils) {
        auto p = base_params(sc, s, seed);
        p["strain_equil"] = v;
        p["strain_sample"] = sc.transient_sample;
        b.add(transient, s, p);
      }
    for (int seed = 1; seed <= sc.sampling_seeds; ++seed)
      for (const double v : sc.samples) {
        auto p = base_params(sc, s, seed);
        p["strain_sample"] = v;
        b.add(sampling, s, p);
      }
    for (int seed = 1; seed <= sc.skin_seeds; ++seed)
      for (const double v : sc.skins) {
        auto p = base_params(sc, s, seed);
        p["skin"] = v;
        p["strain_sample"] = sc.skin_sample;
        b.add(skin, s, p);
      }
    const double adaptive_equil = equil_of(sc, s);
    for (int seed = 1; seed <= sc.adaptive_seeds; ++seed) {
      // The minimum sampled strain is one adaptive check, so the error bar alone decides.
      auto p = base_params(sc, s, seed);
      p["strain_equil"] = adaptive_equil;
      p["strain_sample"] = 0.5;
      p["strain_max"] = sc.adaptive_max;
      p["target_rel_error"] = sc.adaptive_target;
      b.add(adaptive, s, p);
      for (const double v : sc.adaptive_fixed) {
        auto q = base_params(sc, s, seed);
        q["strain_equil"] = adaptive_equil;
        q["strain_sample"] = v;
        b.add(adaptive_fixed, s, q);
      }
    }
    if (s.name == "bi_phi0.80_e0.9")
      for (const int t : {1, 2}) {
        auto p = base_params(sc, s, 1);
        p["N"] = sc.threads_N;
        p["threads"] = t;
        p["strain_equil"] = sc.threads_equil;
        p["strain_sample"] = sc.threads_sample;
        b.add(threads, s, p);
      }
    if (std::find(sc.stiff_states.begin(), sc.stiff_states.end(), s.name) != sc.stiff_states.end())
      for (int seed = 1; seed <= (s.dispersity == "mono" ? sc.stiff_seeds_mono : sc.stiff_seeds); ++seed)
        for (const double v : {0.02, 0.1, 0.2, 0.4}) {
          auto p = base_params(sc, s, seed);
          p["N"] = sc.stiff_N;
          p["tau_c"] = tau_c_stiff;
          p["dt"] = v;
          b.add(stiff, s, p);
        }
    if (std::find(sc.window_states.begin(), sc.window_states.end(), s.name) != sc.window_states.end())
      for (const double v : sc.window_starts) {
        auto p = base_params(sc, s, 1);
        p["strain_equil"] = v + equil_of(sc, s) - sc.equil;
        p["strain_sample"] = sc.window_sample;
        b.add(windows, s, p);
      }
  }
  for (const StatePoint& s : state_points)
    if (equil_of(sc, s) != sc.equil) windows.reference_by_state[s.name] = sc.window_starts.back() + equil_of(sc, s) - sc.equil;
  b.plan.groups = {dt, dt_discrete, N, transient, sampling, skin, threads, adaptive, adaptive_fixed, stiff, windows};
  // Longest first, so two workers finish together.
  std::stable_sort(b.plan.jobs.begin(), b.plan.jobs.end(),
                   [](const Job& a, const Job& c) { return a.estimated_cpu_s > c.estimated_cpu_s; });
  return std::move(b.plan);
}

}  // namespace jamflow::study
