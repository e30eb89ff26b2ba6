// Whole-command tests of `jamflow run / plan / status / table` on tiny runs (N = 32-64): bad
// input, rerun without recomputation, SIGINT/SIGTERM checkpoints, SIGKILL at random moments
// resumed bit for bit, two concurrent runs, corrupt results, --retry-failed, continuation.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fmt/format.h>

#include <random>
#include <set>

#include "campaign/campaign.hpp"
#include "support/command.hpp"
#include "test_support.hpp"

using namespace jamflow::testing;
namespace fs = std::filesystem;

namespace {

const std::string jamflow_bin = JAMFLOW_BINARY;

// Four runs of about 1 s each on this machine (N = 2048, 37 000 steps; at N = 512 the engine of
// c5ca259 took 0.2 s, and a SIGTERM after the first checkpoint found them finished. More steps
// are no way out: the engine fails with a large overlap after ~50 000 steps at these points, see
// the report): long enough to be killed in the middle, with checkpoints every 0.1 s of wall time.
const char* resume_campaign = R"({"name": "resume", "description": "four short runs for the resume tests",
  "base": {"N": 2048, "e": 0.9, "tau_c": 0.001, "strain_equil": 0.3, "strain_sample": 3, "seed": 3},
  "sweep": {"product": [{"phi": [0.78, 0.80]}, {"e": [0.8, 0.9]}]},
  "run": {"checkpoint_interval_s": 0.1}})";

std::string cmd(const std::string& args) { return jamflow_command(args); }

std::vector<std::string> run_ids(const fs::path& ws) {
  std::vector<std::string> ids;
  for (const auto& d : fs::directory_iterator(ws / "runs")) ids.push_back(d.path().filename().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

/// (inode, mtime) of every summary.json: a recomputed run gets a new one.
std::map<std::string, std::pair<ino_t, std::int64_t>> summary_stamps(const fs::path& ws) {
  std::map<std::string, std::pair<ino_t, std::int64_t>> out;
  // A SIGKILL may land before the first run directory exists: then nothing is done yet.
  if (!fs::is_directory(ws / "runs")) return out;
  for (const auto& id : run_ids(ws)) {
    struct stat st {};
    if (::stat((ws / "runs" / id / "summary.json").c_str(), &st) == 0)
      out[id] = {st.st_ino, static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
  }
  return out;
}

/// Attempts that computed the run to the end: those recorded done, and a last attempt without
/// an outcome when the summary exists (killed after writing the summary, before its log entry).
int done_attempts(const fs::path& run_dir) {
  if (!fs::exists(run_dir / "attempts.json")) return 0;
  const auto log = read_json(run_dir / "attempts.json");
  int n = 0;
  for (const auto& a : log) n += a.value("outcome", "") == "done";
  if (!log.empty() && !log.back().contains("outcome") && fs::exists(run_dir / "summary.json")) ++n;
  return n;
}

/// An uninterrupted run of the resume campaign, made once for the whole suite.
class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ref_ = new ScratchDir;
    write_text(*ref_ / "resume.json", resume_campaign);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_command(cmd(fmt("run {} --workspace {} --jobs 2", *ref_ / "resume.json", *ref_ / "ws")));
    ref_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete ref_;
    ref_ = nullptr;
  }
  static std::string fmt(const char* f, const fs::path& a, const fs::path& b) {
    std::string s = f;
    s.replace(s.find("{}"), 2, a.string());
    s.replace(s.find("{}"), 2, b.string());
    return s;
  }
  /// Every run done, with exactly the reference's physics, each computed to the end once.
  static void expect_reference(const fs::path& ws) {
    const auto ids = run_ids(ws);
    ASSERT_EQ(ids, run_ids(*ref_ / "ws"));
    for (const auto& id : ids) {
      ASSERT_TRUE(fs::exists(ws / "runs" / id / "summary.json")) << id;
      EXPECT_EQ(physics_of(read_json(ws / "runs" / id / "summary.json")),
                physics_of(read_json(*ref_ / "ws/runs" / id / "summary.json")))
          << "run " << id << " differs from the uninterrupted run";
      EXPECT_EQ(done_attempts(ws / "runs" / id), 1) << id;
    }
  }
  static ScratchDir* ref_;
  static double ref_seconds_;  ///< wall time of the uninterrupted campaign on this machine now
};
ScratchDir* Resume::ref_ = nullptr;
double Resume::ref_seconds_ = 0;

}  // namespace

TEST(Commands, BadCampaignExitsTwoNamingFilePointerValueAndWritesNothing) {
  ScratchDir d;
  write_text(d / "bad.json", R"({"name": "bad", "base": {"N": 64, "phi": 1.3, "tua_c": 1e-3}})");
  for (const char* sub : {"run", "plan"}) {
    const auto r = run_command(cmd(std::string(sub) + " " + (d / "bad.json").string() + " --workspace " + (d / "ws").string()));
    EXPECT_EQ(r.exit_code, 2) << sub;
    EXPECT_NE(r.err.find((d / "bad.json").string() + ": /base/phi = 1.3: area fraction"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/base/tua_c = 0.001: unknown key \"tua_c\" (did you mean \"tau_c\"?)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "ws")) << sub << " wrote the workspace";
  }
  const auto r = run_command(cmd("run " + (d / "missing.json").string() + " --workspace " + (d / "ws").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(d / "ws"));
}

TEST(Commands, RunPlanStatusTableAndRerunComputesNothing) {
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "small", "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01},
    "sweep": {"product": [{"phi": [0.80, 0.81]}, {"tau_c": [0.01, 0.02]}]}})");
  const std::string ws = (d / "ws").string(), camp = (d / "c.json").string();
  auto plan = run_command(cmd("plan " + camp + " --workspace " + ws));
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_NE(plan.out.find("campaign small (" + camp + "): 4 runs, 4 to create, 0 present"), std::string::npos) << plan.out;
  // particle-steps: N (strain_equil + strain_sample) / (gamma_dot dt), gamma_dot = tau_c / t_c(e = 0.9).
  EXPECT_NE(plan.out.find("assumed"), std::string::npos) << plan.out;
  EXPECT_FALSE(fs::exists(ws)) << "plan wrote the workspace";

  auto r = run_command(cmd("run " + camp + " --workspace " + ws + " --jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run_ids(ws).size(), 4u);
  const auto stamps = summary_stamps(ws);
  EXPECT_EQ(stamps.size(), 4u);
  r = run_command(cmd("run " + camp + " --workspace " + ws + " --jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("4 run(s): 4 done, 0 to run"), std::string::npos) << r.err;
  EXPECT_EQ(summary_stamps(ws), stamps);

  plan = run_command(cmd("plan " + camp + " --workspace " + ws));
  EXPECT_NE(plan.out.find("4 runs, 0 to create, 4 present (4 done)"), std::string::npos) << plan.out;
  EXPECT_NE(plan.out.find("measured: the table scaled by 4 done run(s)"), std::string::npos) << plan.out;

  auto st = run_command(cmd("status --json --workspace " + ws));
  ASSERT_EQ(st.exit_code, 0) << st.err;
  const auto j = nlohmann::json::parse(st.out);
  EXPECT_EQ(j["counts"]["done"], 4);
  EXPECT_EQ(j["total"], 4);
  st = run_command(cmd("status --workspace " + ws));
  EXPECT_NE(st.out.find("planned 0  running 0  done 4  failed 0  corrupt 0  stale 0"), std::string::npos) << st.out;

  const auto t = run_command(cmd("table --workspace " + ws + " --campaign small"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(std::count(t.out.begin(), t.out.end(), '\n'), 5);
  for (const auto& id : run_ids(ws)) {
    const auto s = read_json(d / "ws/runs" / id / "summary.json");
    // The table carries the summary's numbers as shortest round-trip strings.
    EXPECT_NE(t.out.find(::fmt::format("{},{}", s["P_star"]["mean"].get<double>(), s["P_star"]["err"].get<double>())),
              std::string::npos);
  }
  EXPECT_EQ(run_command(cmd("table --workspace " + ws + " --campaign nosuch")).exit_code, 2);
  // --by-point: the four runs are four state points of one seed each.
  const auto bp = run_command(cmd("table --by-point --workspace " + ws + " --campaign small"));
  ASSERT_EQ(bp.exit_code, 0) << bp.err;
  EXPECT_EQ(bp.out.rfind("campaign,n_seeds,seeds,", 0), 0u) << bp.out.substr(0, 80);
  EXPECT_EQ(std::count(bp.out.begin(), bp.out.end(), '\n'), 5);
}

TEST_F(Resume, SigtermCheckpointsExits143AndResumesToTheSameBits) {
  ScratchDir d;
  write_text(d / "resume.json", resume_campaign);
  const fs::path ws = d / "ws";
  Background bg({jamflow_bin, "run", (d / "resume.json").string(), "--workspace", ws.string(), "--jobs", "2"}, d / "log");
  // Wait for a periodic checkpoint, then ask politely.
  ASSERT_TRUE(eventually([&] {
    if (!fs::exists(ws / "runs")) return false;
    for (const auto& id : run_ids(ws)) if (fs::exists(ws / "runs" / id / "checkpoint.h5")) return true;
    return false;
  }, 60)) << read_text(d / "log");
  bg.signal(SIGTERM);
  EXPECT_EQ(bg.wait(), 143) << read_text(d / "log");
  const auto log = read_text(d / "log");
  EXPECT_NE(log.find("checkpoint written"), std::string::npos) << log;
  std::size_t unfinished_with_checkpoint = 0;
  for (const auto& id : run_ids(ws))
    if (!fs::exists(ws / "runs" / id / "summary.json"))
      unfinished_with_checkpoint += fs::exists(ws / "runs" / id / "checkpoint.h5");
  EXPECT_GE(unfinished_with_checkpoint, 1u) << log;
  const auto st = run_command(cmd("status --workspace " + ws.string()));
  EXPECT_NE(st.out.find("resumes from checkpoint"), std::string::npos) << st.out;

  const auto r = run_command(cmd("run " + (d / "resume.json").string() + " --workspace " + ws.string() + " --jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_reference(ws);
  bool resumed = false;
  for (const auto& id : run_ids(ws))
    for (const auto& a : read_json(ws / "runs" / id / "attempts.json")) resumed = resumed || a["resumed"].get<bool>();
  EXPECT_TRUE(resumed) << "no run continued from its checkpoint";
}

TEST_F(Resume, SigintExits130) {
  ScratchDir d;
  write_text(d / "resume.json", resume_campaign);
  const fs::path ws = d / "ws";
  Background bg({jamflow_bin, "run", (d / "resume.json").string(), "--workspace", ws.string()}, d / "log");
  ASSERT_TRUE(eventually([&] { return fs::exists(ws / "runs") && !run_ids(ws).empty() &&
                                      fs::exists(ws / "runs" / run_ids(ws)[0] / "engine.json"); }, 60));
  bg.signal(SIGINT);
  EXPECT_EQ(bg.wait(), 130) << read_text(d / "log");
}

TEST_F(Resume, SigkillAtRandomMomentsThenRerunEqualsUninterruptedRun) {
  ScratchDir d;
  write_text(d / "resume.json", resume_campaign);
  const fs::path ws = d / "ws";
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  // Kill times scaled to this machine's speed, so that four kills land while work remains.
  std::uniform_real_distribution<double> when(0.1 * ref_seconds_, 0.35 * ref_seconds_);
  std::map<std::string, std::pair<ino_t, std::int64_t>> done_before;
  int mid_run_kills = 0;
  for (int round = 0; round < 4; ++round) {
    const double t = when(rng);
    Background bg({jamflow_bin, "run", (d / "resume.json").string(), "--workspace", ws.string(), "--jobs", "2"},
                  d / "log");
    std::this_thread::sleep_for(std::chrono::duration<double>(t));
    bg.signal(SIGKILL);
    const int code = bg.wait();
    EXPECT_TRUE(code == 137 || code == 0) << code;  // 0: it finished before the kill
    mid_run_kills += code == 137 && summary_stamps(ws).size() < 4;
    // Nothing finished before this round was touched in it.
    const auto now = summary_stamps(ws);
    for (const auto& [id, stamp] : done_before) EXPECT_EQ(now.at(id), stamp) << "round " << round << " seed " << seed;
    done_before = now;
    std::cerr << "round " << round << ": SIGKILL after " << t << " s, " << now.size() << " run(s) done (seed " << seed << ")\n";
  }
  EXPECT_GE(mid_run_kills, 2) << "the kills did not land in the middle of runs (reference took " << ref_seconds_ << " s)";
  const auto r = run_command(cmd("run " + (d / "resume.json").string() + " --workspace " + ws.string() + " --jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto final_stamps = summary_stamps(ws);
  for (const auto& [id, stamp] : done_before) EXPECT_EQ(final_stamps.at(id), stamp) << id;
  expect_reference(ws);
}

TEST_F(Resume, TwoConcurrentRunsShareTheWorkAndNeverRunTheSameRun) {
  ScratchDir d;
  write_text(d / "resume.json", resume_campaign);
  const fs::path ws = d / "ws";
  Background a({jamflow_bin, "run", (d / "resume.json").string(), "--workspace", ws.string(), "--jobs", "2"}, d / "a.log");
  Background b({jamflow_bin, "run", (d / "resume.json").string(), "--workspace", ws.string(), "--jobs", "2"}, d / "b.log");
  EXPECT_EQ(a.wait(), 0) << read_text(d / "a.log");
  EXPECT_EQ(b.wait(), 0) << read_text(d / "b.log");
  expect_reference(ws);  // includes: each run has exactly one attempt that finished
  for (const auto& id : run_ids(ws)) {
    // No attempt was cut short either: two processes never computed one run at the same time.
    for (const auto& at : read_json(ws / "runs" / id / "attempts.json")) EXPECT_EQ(at["outcome"], "done") << id;
  }
}

TEST(Commands, CorruptResultIsReportedWhileTheRestCompletes) {
  ScratchDir d;
  write_text(d / "a.json", R"({"name": "a", "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01},
    "sweep": {"product": [{"phi": [0.80, 0.81]}]}})");
  write_text(d / "b.json", R"({"name": "b", "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01},
    "sweep": {"product": [{"phi": [0.80, 0.81, 0.82, 0.83]}]}})");
  const std::string ws = (d / "ws").string();
  ASSERT_EQ(run_command(cmd("run " + (d / "a.json").string() + " --workspace " + ws)).exit_code, 0);
  const auto ids = run_ids(ws);
  ASSERT_EQ(ids.size(), 2u);
  write_text(d / "ws/runs" / ids[0] / "result.h5", "overwritten by a bad disk");
  auto r = run_command(cmd("run " + (d / "b.json").string() + " --workspace " + ws));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("run " + ids[0] + " is CORRUPT: result.h5 is missing or unreadable"), std::string::npos) << r.err;
  const auto st = nlohmann::json::parse(run_command(cmd("status --json --workspace " + ws)).out);
  EXPECT_EQ(st["counts"]["done"], 3);
  EXPECT_EQ(st["counts"]["corrupt"], 1);
  // The table leaves the corrupt run out; --retry-failed recomputes it and keeps the bad files aside.
  const auto t = run_command(cmd("table --workspace " + ws));
  EXPECT_EQ(t.out.find(ids[0]), std::string::npos);
  r = run_command(cmd("run " + (d / "b.json").string() + " --workspace " + ws + " --retry-failed"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  bool aside = false;
  for (const auto& e : fs::directory_iterator(d / "ws/runs" / ids[0])) aside = aside || e.path().filename().string().rfind("corrupt.", 0) == 0;
  EXPECT_TRUE(aside);
  EXPECT_EQ(nlohmann::json::parse(run_command(cmd("status --json --workspace " + ws)).out)["counts"]["done"], 4);
}

TEST(Commands, FailedRunIsKeptUntilRetryFailed) {
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "f", "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01, "phi": 0.8}})");
  const std::string ws = (d / "ws").string(), camp = (d / "c.json").string();
  ASSERT_EQ(run_command(cmd("plan " + camp + " --workspace " + ws)).exit_code, 0);
  // A failure recorded by an earlier attempt (the engine's own failure paths are sim's tests).
  const std::string id = jamflow::campaign::load_campaigns(d / "c.json").at(0).runs.at(0).id;
  fs::create_directories(d / "ws/runs" / id);
  write_text(d / "ws/runs" / id / "params.json",
             jamflow::campaign::load_campaigns(d / "c.json").at(0).runs.at(0).params.dump());
  write_text(d / "ws/runs" / id / "failure.json", R"({"status": "failed", "reason": "failure: overlap"})");
  auto r = run_command(cmd("run " + camp + " --workspace " + ws));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("failed earlier (failure: overlap); --retry-failed reruns it"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "ws/runs" / id / "summary.json"));
  r = run_command(cmd("run " + camp + " --workspace " + ws + " --retry-failed"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "ws/runs" / id / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "ws/runs" / id / "failure.json"));
}

TEST(Commands, ContinuationRunsTheChainInOrder) {
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "chain", "protocol": "continuation",
    "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01},
    "sweep": {"product": [{"phi": [0.80, 0.81, 0.82]}]}})");
  const auto runs = jamflow::campaign::load_campaigns(d / "c.json").at(0).runs;
  const auto r = run_command(cmd("run " + (d / "c.json").string() + " --workspace " + (d / "ws").string() + " --jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double previous_start = 0;
  for (const auto& run : runs) {
    const auto attempts = read_json(d / "ws/runs" / run.id / "attempts.json");
    ASSERT_EQ(attempts.size(), 1u);
    EXPECT_GE(attempts[0]["started"].get<double>(), previous_start) << "a run started before its predecessor ended";
    previous_start = attempts[0]["ended"].get<double>();
  }
  EXPECT_EQ(read_json(d / "ws/runs" / runs[2].id / "params.json")["predecessor"], runs[1].id);
}
