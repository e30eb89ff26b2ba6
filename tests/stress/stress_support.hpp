#pragma once
// Shared helpers of the numerical-stability stress suite (issue 7, "Stress suite").
// Black-box: only the public engine API (sim/engine.hpp) and the documented result.h5 layout
// (final_state group: x, y, vx, vy, diameter datasets; L, offset, gamma_dot attributes), read
// here with the HDF5 C API; hand-built starts are written with the project's sim/hdf5_file.hpp.

#include <gtest/gtest.h>

#include <hdf5.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/engine.hpp"
#include "sim/hdf5_file.hpp"

namespace stress {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace jamflow::sim;

/// Every observable `jamflow sim` prints (DESIGN.md §6).
inline const std::vector<std::string>& observable_names() {
  static const std::vector<std::string> n = {
      "P_star", "eta_star", "T", "T_star", "Z", "pressure", "shear_stress", "viscosity", "omega",
      "collision_rate", "tau_E_star", "tau_cE_star", "tau_omega_star", "tau_c_omega_star"};
  return n;
}

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/jamflow-stress-XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(path); }
};

struct FinalState {
  double L = 0, offset = 0, gamma_dot = 0;
  std::vector<double> x, y, vx, vy, diameter;
  std::vector<double> T_series;  ///< result.h5 series/T (sampling stage), when read from a result
};

inline double read_attr(hid_t obj, const char* name) {
  double v = std::numeric_limits<double>::quiet_NaN();
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a >= 0) {
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
  }
  return v;
}

inline std::vector<double> read_doubles(hid_t g, const char* name) {
  std::vector<double> out;
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  if (d < 0) return out;
  hid_t sp = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  out.resize(static_cast<std::size_t>(n));
  if (n > 0) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(sp);
  H5Dclose(d);
  return out;
}

inline FinalState read_final_state(const fs::path& result) {
  FinalState s;
  hid_t f = H5Fopen(result.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return s;
  hid_t g = H5Gopen2(f, "final_state", H5P_DEFAULT);
  if (g >= 0) {
    s.L = read_attr(g, "L");
    s.offset = read_attr(g, "offset");
    s.gamma_dot = read_attr(g, "gamma_dot");
    s.x = read_doubles(g, "x");
    s.y = read_doubles(g, "y");
    s.vx = read_doubles(g, "vx");
    s.vy = read_doubles(g, "vy");
    s.diameter = read_doubles(g, "diameter");
    H5Gclose(g);
  }
  if (H5Lexists(f, "series", H5P_DEFAULT) > 0) {
    hid_t series = H5Gopen2(f, "series", H5P_DEFAULT);
    if (H5Lexists(series, "T", H5P_DEFAULT) > 0) s.T_series = read_doubles(series, "T");
    H5Gclose(series);
  }
  H5Fclose(f);
  return s;
}

/// A hand-built start in the documented final_state layout, for a continuation run
/// (RunOptions::files.initial_state): the engine takes it as it is, without overlap removal.
/// Written with the project's HDF5 helpers (sim/hdf5_file.hpp); the reading above stays the
/// suite's own, so that the documented layout is checked independently of the engine's reader.
inline void write_initial_state(const fs::path& path, const FinalState& s) {
  namespace h5 = jamflow::sim::h5;
  h5::write_atomically(path, [&](hid_t f) {
    h5::Handle g = h5::create_group(f, "final_state");
    h5::attr(g.id(), "L", s.L);
    h5::attr(g.id(), "offset", s.offset);
    h5::attr(g.id(), "gamma_dot", s.gamma_dot);
    for (const auto& [name, v] : {std::pair{"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy}, {"diameter", &s.diameter}})
      h5::write(g.id(), name, *v);
  });
}

/// A run with a result file, so the final state can be inspected.
struct Case {
  Parameters p;
  Derived d;
  RunOutcome out;
  FinalState final_state;
  double seconds = 0;
};

/// `start`, when given, is the run's initial state (a continuation start, no preparation).
inline Case run_case(const json& j, const FinalState* start = nullptr) {
  Case c;
  c.p = parameters_from_json(j);
  c.d = derive(c.p);
  TempDir dir;
  RunOptions o;
  if (start) {
    o.files.initial_state = dir.path / "start.h5";
    write_initial_state(o.files.initial_state, *start);
  }
  o.files.result = dir.path / "result.h5";
  o.checkpoint_interval_s = 1e9;
  c.out = run(c.p, o);
  if (fs::exists(o.files.result)) c.final_state = read_final_state(o.files.result);
  c.seconds = c.out.summary.value("wall_s", 0.0);
  return c;
}

inline double mean_of(const json& s, const std::string& name) {
  if (!s.contains(name) || !s[name].contains("mean") || !s[name]["mean"].is_number())
    return std::numeric_limits<double>::quiet_NaN();
  return s[name]["mean"].get<double>();
}

/// The run ran as long as it was asked, and no longer: every case has a step cap. A done
/// fixed-strain run ends within a step of strain_equil + strain_sample for each of its two
/// stages (each rounds its strain up to whole steps), an adaptive one at most at strain_equil +
/// strain_max; a failed run never beyond that. (The summary's strain is its steps × γ̇Δt, so
/// checking one against the other would test nothing; this checks both against the request.)
inline void expect_strain_as_asked(const Case& c) {
  const auto& s = c.out.summary;
  const double strain = s.at("strain").get<double>();
  const double per_step = c.d.gamma_dot * c.p.dt;
  const double asked = c.p.strain_equil + (c.p.target_rel_error > 0 ? c.p.strain_max : c.p.strain_sample);
  EXPECT_LE(strain, asked + 2 * per_step * (1 + 1e-9)) << "ran beyond the request: " << s.dump();
  EXPECT_LE(s.at("steps").get<long long>(), static_cast<long long>(asked / per_step) + 2) << s.dump();
  if (c.out.status == RunStatus::done && c.p.target_rel_error == 0) {
    EXPECT_GE(strain, asked - 1e-9 * asked) << "stopped short of the request: " << s.dump();
  }
}

/// A done run: every observable printed, mean and error finite, errors non-negative,
/// and the sign constraints that hold for any state of repulsive soft disks.
inline void expect_done_and_sensible(const Case& c) {
  const auto& s = c.out.summary;
  ASSERT_EQ(c.out.status, RunStatus::done) << s.dump();
  ASSERT_EQ(s.at("status"), "done");
  EXPECT_FALSE(s.contains("failure"));
  EXPECT_GT(s.at("steps").get<long long>(), 0);
  expect_strain_as_asked(c);
  for (const auto& name : observable_names()) {
    ASSERT_TRUE(s.contains(name)) << name << " missing: " << s.dump();
    ASSERT_TRUE(s[name]["mean"].is_number()) << name << ": " << s[name].dump();
    EXPECT_TRUE(std::isfinite(s[name]["mean"].get<double>())) << name << ": " << s[name].dump();
    if (s[name]["err"].is_number()) {
      EXPECT_TRUE(std::isfinite(s[name]["err"].get<double>())) << name << ": " << s[name].dump();
      EXPECT_GE(s[name]["err"].get<double>(), 0) << name;
    } else {
      ADD_FAILURE() << name << " err is not a number: " << s[name].dump();
    }
  }
  EXPECT_GT(mean_of(s, "T"), 0) << "kinetic temperature of a moving state";
  EXPECT_GE(mean_of(s, "T_star"), 0);
  EXPECT_GE(mean_of(s, "Z"), 0);
  EXPECT_GE(mean_of(s, "collision_rate"), 0);
  // P = (1/2V)<Σ r f + Σ p²/m>: the kinetic part is positive and the elastic part of a
  // repulsive contact too; only the dashpot may pull, and never more than the springs push.
  EXPECT_GT(mean_of(s, "pressure"), 0);
}

/// A failed run: a clean status with a diagnostic naming step, particle and quantity.
inline void expect_clean_failure(const Case& c) {
  const auto& s = c.out.summary;
  ASSERT_EQ(c.out.status, RunStatus::failed) << s.dump();
  ASSERT_EQ(s.at("status"), "failed");
  ASSERT_TRUE(s.contains("failure")) << s.dump();
  const auto& f = s["failure"];
  ASSERT_TRUE(f.contains("step") && f.contains("particle") && f.contains("quantity") && f.contains("value")) << f.dump();
  const long long step = f["step"].get<long long>();
  EXPECT_GT(step, 0);
  EXPECT_LE(step, s.at("steps").get<long long>());
  const int particle = f["particle"].get<int>();
  EXPECT_GE(particle, -1);
  EXPECT_LT(particle, c.p.N);
  static const std::set<std::string> quantities = {"x", "y", "vx", "vy", "overlap", "temperature"};
  EXPECT_TRUE(quantities.count(f["quantity"].get<std::string>())) << f.dump();
  if (f["quantity"] == "overlap") {
    EXPECT_GE(particle, 0);
    EXPECT_GT(f["value"].get<double>(), 0.3) << "overlap failures are beyond 0.3 sigma_ij";
  }
  if (f["quantity"] == "temperature") {
    EXPECT_GT(f["value"].get<double>(), 1.0);
  }
  expect_strain_as_asked(c);
}

/// Either outcome is acceptable, but never a silent one: done and sensible, or failed cleanly.
inline void expect_done_or_clean_failure(const Case& c) {
  if (c.out.status == RunStatus::done) {
    expect_done_and_sensible(c);
  } else {
    expect_clean_failure(c);
  }
}

/// One line per case for the table of measured outcomes in README.md (stress suite section).
inline void report(const char* name, const Case& c) {
  const auto& s = c.out.summary;
  std::string f = s.contains("failure") ? s["failure"].dump() : "";
  std::printf("STRESS %s: status=%s steps=%lld strain=%.6g wall=%.3fs T*=%.4g P*=%.4g Z=%.3g %s\n", name,
              s.value("status", std::string("?")).c_str(), s.value("steps", 0LL), s.value("strain", 0.0),
              s.value("wall_s", 0.0), mean_of(s, "T_star"), mean_of(s, "P_star"), mean_of(s, "Z"), f.c_str());
}

/// Σ_i v_iy is conserved exactly by pair forces (Newton's third law) and by Lees–Edwards
/// crossings (they change x and v_x only); preparation removes the centre-of-mass velocity.
/// So |Σ v_y| must stay at round-off: N × steps-independent ε × velocity scale.
inline void expect_vy_momentum_conserved(const Case& c) {
  const auto& fs_ = c.final_state;
  ASSERT_EQ(static_cast<int>(fs_.vy.size()), c.p.N) << "final state not readable";
  double sum = 0, scale = 0;
  for (double v : fs_.vy) sum += v, scale = std::max(scale, std::abs(v));
  // Round-off of N additions per step, accumulated as a random walk over the steps.
  const double steps = static_cast<double>(c.out.summary.at("steps").get<long long>());
  const double tol = 64 * std::numeric_limits<double>::epsilon() * c.p.N * std::max(scale, 1e-300) *
                     std::sqrt(std::max(1.0, steps));
  EXPECT_LE(std::abs(sum), tol) << "sum vy = " << sum << " (max |vy| = " << scale << ")";
}

/// The Lees–Edwards offset is kept in [0, L) and equals γ̇ L t mod L to round-off.
inline void expect_offset_precise(const Case& c) {
  const auto& f = c.final_state;
  ASSERT_TRUE(std::isfinite(f.offset));
  EXPECT_GE(f.offset, 0);
  EXPECT_LT(f.offset, f.L);
  const long long steps = c.out.summary.at("steps").get<long long>();
  const double t = c.p.dt * static_cast<double>(steps);
  const double expected = std::fmod(c.d.gamma_dot * c.d.L * t, c.d.L);
  double diff = std::abs(f.offset - expected);
  diff = std::min(diff, c.d.L - diff);  // the same point of the circle
  // Each step adds γ̇LΔt with one rounding of ~ε L: a linear worst case over the steps.
  const double tol = 4 * std::numeric_limits<double>::epsilon() * c.d.L * static_cast<double>(steps);
  EXPECT_LE(diff, tol) << "offset " << f.offset << " expected " << expected << " L " << f.L;
}

}  // namespace stress
