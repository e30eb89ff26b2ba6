// Whole runs: checkpoint/restart bit-exactness, checkpoint rotation, measure omissions skip
// work, failure detection, result.h5 read-back, continuation start.

#include <gtest/gtest.h>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "sim/failure_check.hpp"
#include "sim/hdf5_file.hpp"
#include "sim/run_internal.hpp"

using namespace jamflow::sim;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/jamflow-sim-test-XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(path); }
  RunFiles files() const {
    return {path / "checkpoint.h5", path / "checkpoint.prev.h5", path / "result.h5", {}};
  }
};

Parameters small_run(const nlohmann::json& extra = nlohmann::json::object()) {
  nlohmann::json j = {{"N", 160}, {"phi", 0.80}, {"e", 0.9}, {"tau_c", 5e-3}, {"strain_equil", 0.3},
                      {"strain_sample", 0.6}, {"sample_every", 7}};
  j.update(extra);
  return parameters_from_json(j);
}

/// The summary without what a stopwatch decides.
nlohmann::json physics(nlohmann::json s) {
  s.erase("wall_s");
  s.erase("cpu_s");
  s.erase("particle_steps_per_s");
  return s;
}

RunOptions options_in(const TempDir& d) {
  RunOptions o;
  o.files = d.files();
  return o;
}

/// A run done whole in one directory (files oa) and the same run interrupted and resumed in another (ob).
struct WholeAndResumed {
  TempDir a, b;
  RunOptions oa, ob;
  RunOutcome whole;
  explicit WholeAndResumed(const Parameters& p) : oa(options_in(a)), ob(options_in(b)), whole(run(p, oa)) {}
};

double clock_attribute(const fs::path& checkpoint, const char* name) {
  h5::Handle f = h5::open_file(checkpoint);
  h5::Handle g = h5::open_group(f.id(), "clock");
  return h5::attr_double(g.id(), name);
}

std::vector<double> dataset(const fs::path& file, const std::string& name) {
  h5::Handle f = h5::open_file(file);
  return h5::read_doubles(f.id(), name);
}

}  // namespace

TEST(Checkpoint, InterruptedAndResumedRunIsBitIdentical) {
  const Parameters p = small_run({{"measure", {"stress", "temperature", "contacts", "collisions", "profile"}}});
  TempDir a, b;
  RunOptions oa;
  oa.files = a.files();
  const RunOutcome whole = run(p, oa);
  ASSERT_EQ(whole.status, RunStatus::done);

  RunOptions ob;
  ob.files = b.files();
  const long long steps = whole.summary["steps"].get<long long>();
  const long long equil = steps / 4, sampling = steps * 3 / 4 + 3;  // one stop in each stage
  EXPECT_EQ(run_counted(p, ob, nullptr, equil).status, RunStatus::interrupted);
  ASSERT_TRUE(fs::exists(ob.files.checkpoint));
  EXPECT_EQ(run_counted(p, ob, nullptr, sampling).status, RunStatus::interrupted);
  EXPECT_TRUE(fs::exists(ob.files.checkpoint_prev));  // rotated
  const RunOutcome resumed = run(p, ob);
  ASSERT_EQ(resumed.status, RunStatus::done);

  EXPECT_EQ(physics(resumed.summary).dump(), physics(whole.summary).dump());
  for (const char* series : {"series/T", "series/P", "series/S", "series/Z", "series/collision_rate",
                             "final_state/x", "final_state/vx", "profile/u"}) {
    const auto x = dataset(oa.files.result, series), y = dataset(ob.files.result, series);
    ASSERT_EQ(x.size(), y.size()) << series;
    EXPECT_EQ(0, std::memcmp(x.data(), y.data(), x.size() * sizeof(double))) << series;
  }
}

TEST(Checkpoint, FallsBackToThePreviousWhenTheNewestIsUnreadable) {
  const Parameters p = small_run();
  WholeAndResumed t(p);
  RunOptions& ob = t.ob;
  const RunOutcome& whole = t.whole;
  run_counted(p, ob, nullptr, 400);
  run_counted(p, ob, nullptr, 800);
  {  // a torn newest checkpoint
    std::ofstream f(ob.files.checkpoint, std::ios::trunc);
    f << "not an HDF5 file";
  }
  const RunOutcome resumed = run(p, ob);  // continues from step 400
  EXPECT_EQ(physics(resumed.summary).dump(), physics(whole.summary).dump());
}

// A newest checkpoint that reads as HDF5 but whose list names a particle beyond N (the pair
// loop would read past the positions) is refused like a torn one: the run resumes from the
// previous checkpoint and ends as the uninterrupted run does.
TEST(Checkpoint, ANeighbourListNamingAParticleBeyondNFallsBackToThePrevious) {
  const Parameters p = small_run();
  WholeAndResumed t(p);
  run_counted(p, t.ob, nullptr, 400);
  run_counted(p, t.ob, nullptr, 800);
  {
    h5::Handle f(H5Fopen(t.ob.files.checkpoint.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    h5::Handle g = h5::open_group(f.id(), "list");
    std::vector<std::int32_t> j = h5::read_ints(g.id(), "j");
    ASSERT_FALSE(j.empty());
    j.back() = 1 << 26;  // far beyond N: read unchecked, it would fault
    h5::Handle d(H5Dopen2(g.id(), "j", H5P_DEFAULT), H5Dclose);
    ASSERT_GE(H5Dwrite(d.id(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, j.data()), 0);
  }
  const RunOutcome resumed = run(p, t.ob);  // continues from step 400
  ASSERT_EQ(resumed.status, RunStatus::done);
  EXPECT_EQ(physics(resumed.summary).dump(), physics(t.whole.summary).dump());
}

TEST(Checkpoint, StopSignalInterruptsAndCheckpointsWithTheSignal) {
  const Parameters p = small_run();
  TempDir a;
  RunOptions o = options_in(a);
  std::atomic<int> stop{15};
  o.stop_signal = &stop;
  const RunOutcome r = run(p, o);
  EXPECT_EQ(r.status, RunStatus::interrupted);
  EXPECT_TRUE(r.summary.is_null() || r.summary.empty());
}

TEST(Checkpoint, CpuAndWallSecondsAreCarriedAcrossRestarts) {
  // Most of the run in the first session, the rest after a restart: a resumed run that counted
  // only its own session would report a fraction of the first session's seconds.
  const Parameters p = small_run();
  WholeAndResumed t(p);
  RunOptions& ob = t.ob;
  const RunOutcome& whole = t.whole;
  ASSERT_EQ(whole.status, RunStatus::done);
  const double cpu = whole.summary["cpu_s"].get<double>(), wall = whole.summary["wall_s"].get<double>();
  EXPECT_GT(cpu, 0);
  EXPECT_LE(cpu, wall + 1e-3);  // one thread: its CPU time cannot outrun the clock on the wall

  const long long steps = whole.summary["steps"].get<long long>();
  ASSERT_EQ(run_counted(p, ob, nullptr, steps * 9 / 10).status, RunStatus::interrupted);
  const double cpu_first = clock_attribute(ob.files.checkpoint, "cpu_before");
  const double wall_first = clock_attribute(ob.files.checkpoint, "wall_before");
  EXPECT_GT(cpu_first, 0);
  const RunOutcome resumed = run(p, ob);
  ASSERT_EQ(resumed.status, RunStatus::done);
  EXPECT_GT(resumed.summary["cpu_s"].get<double>(), cpu_first);
  EXPECT_GT(resumed.summary["wall_s"].get<double>(), wall_first);
  EXPECT_EQ(physics(resumed.summary).dump(), physics(whole.summary).dump());
}

TEST(Checkpoint, CheckpointWithoutCpuSecondsStillResumes) {
  // Checkpoints written before cpu_s existed: the earlier sessions are counted at their wall time.
  const Parameters p = small_run();
  TempDir b;
  RunOptions ob = options_in(b);
  ASSERT_EQ(run_counted(p, ob, nullptr, 600).status, RunStatus::interrupted);
  const double wall_first = clock_attribute(ob.files.checkpoint, "wall_before");
  {
    h5::Handle f(H5Fopen(ob.files.checkpoint.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    h5::Handle g = h5::open_group(f.id(), "clock");
    ASSERT_GE(H5Adelete(g.id(), "cpu_before"), 0);
  }
  const RunOutcome resumed = run(p, ob);
  ASSERT_EQ(resumed.status, RunStatus::done);
  EXPECT_GE(resumed.summary["cpu_s"].get<double>(), wall_first);
}

TEST(Measure, OmittedMeasurementsSkipTheirWork) {
  WorkCounters all, some;
  const RunOutcome full =
      run_counted(small_run({{"measure", {"stress", "temperature", "contacts", "collisions", "profile", "snapshots"}}}),
                  {}, &all);
  const RunOutcome light = run_counted(small_run({{"measure", {"temperature"}}}), {}, &some);
  const long long samples = static_cast<long long>(full.summary["strain_sampled"].get<double>() /
                                                    (derive(small_run()).gamma_dot * 0.2 * 7) + 1e-6);
  EXPECT_NEAR(all.virial_evaluations, samples, 1);  // the virial only on sampling steps
  EXPECT_EQ(all.tracked_steps, full.summary["steps"].get<long long>());
  EXPECT_EQ(all.profile_samples, all.virial_evaluations);
  EXPECT_GE(all.snapshots, 2);
  EXPECT_EQ(some.virial_evaluations, 0);
  EXPECT_EQ(some.tracked_steps, 0);
  EXPECT_EQ(some.profile_samples, 0);
  EXPECT_EQ(some.snapshots, 0);
  EXPECT_EQ(some.kinetic_samples, all.kinetic_samples);
  // Only what was measured is reported.
  EXPECT_TRUE(light.summary.contains("T"));
  for (const char* key : {"P_star", "eta_star", "Z", "collision_rate", "pressure", "omega"})
    EXPECT_FALSE(light.summary.contains(key)) << key;
}

TEST(Failure, RunawayOverlapEndsTheRunWithADiagnostic) {
  // Starting far too hot in a dense packing drives overlaps beyond 0.3 σ within a few steps.
  const Parameters p = small_run({{"phi", 0.9}, {"initial_temperature", 0.5}});
  const RunOutcome r = run(p, {});
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.summary["status"], "failed");
  const auto& f = r.summary["failure"];
  EXPECT_EQ(f["quantity"], "overlap");
  EXPECT_GT(f["value"].get<double>(), max_overlap_ratio);
  EXPECT_GE(f["step"].get<long long>(), 1);
  EXPECT_GE(f["particle"].get<int>(), 0);
  EXPECT_LT(f["particle"].get<int>(), p.N);
  EXPECT_FALSE(r.summary.contains("P_star"));
}

TEST(Failure, NonFiniteStateIsFound) {
  State s;
  s.resize(5);
  s.id = {4, 3, 2, 1, 0};
  s.vy[2] = std::nan("");
  const auto f = non_finite(s, 17);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->particle, 2);
  EXPECT_EQ(f->quantity, "vy");
  EXPECT_EQ(f->step, 17);
  EXPECT_FALSE(non_finite(State{}, 0).has_value());
}

TEST(Result, ProfileAndSnapshotsReadBack) {
  const Parameters p = small_run({{"measure", {"temperature", "profile", "snapshots"}}});
  TempDir a;
  RunOptions o;
  o.files = a.files();
  ASSERT_EQ(run(p, o).status, RunStatus::done);
  const ResultData r = read_result(o.files.result);
  EXPECT_EQ(r.parameters, parameters_to_json(p));
  EXPECT_NEAR(r.L, derive(p).L, 1e-12);
  ASSERT_TRUE(r.profile.has_value());
  ASSERT_EQ(r.profile->y.size(), 20u);
  // The imposed and sustained mean flow: u(y) ≈ γ̇ y. The outer bins lean on the boundary.
  const double g = derive(p).gamma_dot;
  for (std::size_t b = 0; b < 20; ++b) EXPECT_NEAR(r.profile->u[b], g * r.profile->y[b], 0.35 * g * r.L / 2) << b;
  EXPECT_GT(r.profile->u[19], r.profile->u[0]);
  ASSERT_GE(r.snapshots.size(), 2u);
  EXPECT_EQ(r.snapshots[0].x.size(), static_cast<std::size_t>(p.N));
  EXPECT_LT(r.snapshots.front().strain, r.snapshots.back().strain);
  EXPECT_THROW(read_result(a.path / "missing.h5"), std::runtime_error);
}

TEST(Result, FinalStateStartsAContinuationRun) {
  const Parameters p = small_run();
  TempDir a, b;
  RunOptions oa;
  oa.files = a.files();
  ASSERT_EQ(run(p, oa).status, RunStatus::done);
  RunOptions ob;
  ob.files = b.files();
  ob.files.initial_state = oa.files.result;
  const RunOutcome r = run(small_run({{"phi", 0.81}, {"predecessor", "abc"}}), ob);
  EXPECT_EQ(r.status, RunStatus::done);
  EXPECT_EQ(r.summary["parameters"]["predecessor"], "abc");
  EXPECT_FALSE(r.summary.contains("preparation"));  // it started from a state, not a preparation
}

// The summary says what the preparation's overlap removal reached (the restart tests above
// compare whole summaries, so a resumed run reports its first session's preparation).
TEST(Result, SummaryReportsWhatTheOverlapRemovalReached) {
  const RunOutcome below = run(small_run());
  ASSERT_TRUE(below.summary.contains("preparation"));
  const auto& b = below.summary["preparation"];
  EXPECT_TRUE(b["overlaps_removed"].get<bool>());
  EXPECT_LT(b["elastic_energy_per_particle"].get<double>(), 1e-10);
  EXPECT_GT(b["overlap_removal_steps"].get<long long>(), 0);  // random placement overlaps
  EXPECT_LE(b["overlap_removal_steps"].get<long long>(), 1500);
  // Above jamming (φ = 0.90) overlaps remain: of order (φ − φ_J)² per particle, ~1e-4.
  const RunOutcome above = run(small_run({{"phi", 0.90}, {"strain_equil", 0.1}, {"strain_sample", 0.1}}));
  const auto& a = above.summary["preparation"];
  EXPECT_FALSE(a["overlaps_removed"].get<bool>());
  EXPECT_GT(a["elastic_energy_per_particle"].get<double>(), 1e-6);
  EXPECT_LT(a["elastic_energy_per_particle"].get<double>(), 1e-2);
}

// A non-finite value inside a run (here planted in the start state of a continuation run) ends
// it as "failed" at the first step that checks — the first sampling step —, naming the particle
// by its original number and the array, at one thread and on a team (where the chunks check
// themselves inside the step).
TEST(Failure, NonFiniteStateEndsTheRunAtTheFirstCheckingStepWithTheParticle) {
  // Dilute (φ = 0.3, Z ≈ 0.03), so that the planted particle is out of contact at the start: a
  // contact's dashpot would hand the NaN to its partner in the first force evaluation, and the
  // diagnostic names the first non-finite value in state order, which could then be the partner.
  TempDir a;
  RunOptions oa;
  oa.files = a.files();
  ASSERT_EQ(run(small_run({{"phi", 0.3}}), oa).status, RunStatus::done);
  constexpr int planted = 37;
  {
    const hid_t f = H5Fopen(oa.files.result.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t d = H5Dopen2(f, "final_state/vy", H5P_DEFAULT);
    ASSERT_GE(d, 0);
    std::vector<double> vy(160);
    ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vy.data()), 0);
    vy[planted] = std::numeric_limits<double>::quiet_NaN();
    ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vy.data()), 0);
    H5Dclose(d);
    H5Fclose(f);
  }
  for (const int threads : {1, 2}) {
    TempDir b;
    RunOptions ob;
    ob.files = b.files();
    ob.files.initial_state = oa.files.result;
    const RunOutcome r = run(small_run({{"phi", 0.3}, {"strain_equil", 0.0}, {"threads", threads}}), ob);
    ASSERT_EQ(r.status, RunStatus::failed) << threads;
    const nlohmann::json& f = r.summary["failure"];
    EXPECT_EQ(f["step"], 7) << "sample_every = 7: the first step that checks";
    EXPECT_EQ(f["particle"], planted);
    EXPECT_EQ(f["quantity"], "y") << "the NaN velocity moved the particle in the first drift";
    EXPECT_TRUE(fs::exists(ob.files.result)) << "a failed run still writes its result with the diagnostic";
  }
}
