// The SLURM executor end to end on a real single-node cluster that the test starts itself
// (scripts/slurm-single-node.sh: munged + slurmctld + slurmd, no accounting): an array of four
// runs, one task cancelled while running, then resumed from its checkpoint by a second
// `jamflow run --executor slurm`; and six short runs bundled three per array task, with the
// results of a local execution. Skipped, with the reason printed, where SLURM cannot start.
#include <gtest/gtest.h>
#include <sys/file.h>

#include <cstdlib>

#include "support/command.hpp"
#include "test_support.hpp"

using namespace jamflow::testing;
namespace fs = std::filesystem;

namespace {

std::string g_skip_reason;
std::string g_slurm_dir;

std::string slurm_script() { return std::string(JAMFLOW_SOURCE_DIR) + "/scripts/slurm-single-node.sh"; }

/// Starts the cluster once for this program; exports SLURM_CONF for jamflow and the clients.
class SlurmCluster : public ::testing::Environment {
 public:
  void SetUp() override {
    if (::geteuid() != 0) {
      g_skip_reason = "the single-node SLURM recipe needs root to start its daemons";
      return;
    }
    if (!fs::exists("/usr/sbin/slurmctld") || !fs::exists("/usr/sbin/slurmd") || !fs::exists("/usr/sbin/munged")) {
      g_skip_reason = "SLURM is not installed (munge slurmctld slurmd slurm-client; scripts/quickstart.sh test installs them)";
      return;
    }
    // One test cluster at a time on this machine: `ctest -j` runs each case as its own
    // process, and each would start a cluster on the same ports (the second then fails to
    // start and skips). The lock is released at TearDown, or when this process dies.
    lock_fd_ = ::open("/tmp/jamflow-slurm-test.lock", O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ >= 0) ::flock(lock_fd_, LOCK_EX);
    // Own directory and ports, so a cluster someone else runs on this machine is left alone.
    g_slurm_dir = "/tmp/jamflow-slurm-test-" + std::to_string(::getpid());
    const std::string env = "SLURM_CI_DIR=" + g_slurm_dir +
                            " SLURM_CI_CTLD_PORT=16917 SLURM_CI_SLURMD_PORT=16918 SLURM_CI_CPUS=4 SLURM_CI_TIMEOUT=60 ";
    const auto r = run_command(env + "bash " + slurm_script() + " up");
    if (r.exit_code != 0) {
      g_skip_reason = "could not start SLURM: " + r.err.substr(r.err.size() > 600 ? r.err.size() - 600 : 0);
      return;
    }
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("export ", 0) != 0) continue;
      const auto eq = line.find('=');
      ::setenv(line.substr(7, eq - 7).c_str(), line.substr(eq + 1).c_str(), 1);
    }
    if (!std::getenv("SLURM_CONF")) g_skip_reason = "the SLURM recipe printed no SLURM_CONF";
  }
  void TearDown() override {
    // Also after a failed start: its daemons that did start (munged) must not outlive the test.
    if (!g_slurm_dir.empty())
      run_command("SLURM_CI_DIR=" + g_slurm_dir + " SLURM_CI_CTLD_PORT=16917 SLURM_CI_SLURMD_PORT=16918 bash " +
                  slurm_script() + " down");
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }

 private:
  int lock_fd_ = -1;
};
const auto* const cluster = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

std::string squeue_state(const std::string& task) {
  auto r = run_command("squeue -h -t all -o %T -j " + task);
  std::string s = r.out;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

bool queue_empty(const std::string& job) {
  return run_command("squeue -h -r -t PD,CF,R,CG,S -j " + job).out.empty();
}

}  // namespace

TEST(Slurm, ArrayOfFourRunsOneCancelledAndResumed) {
  if (!g_skip_reason.empty()) GTEST_SKIP() << g_skip_reason;
  ScratchDir d;
  // Long enough that the cancel lands mid-run: the first checkpoint comes after 0.2 s, and with
  // strain_sample 3 the engine of 2026-12-22 finished a run in 0.29 s, before scancel's SIGTERM
  // arrived (one fresh-clone CI in four failed so). Strain 15 gives ~1.2 s per run.
  write_text(d / "c.json", R"({"name": "slurm4", "description": "four runs as one SLURM array",
    "base": {"N": 1024, "e": 0.9, "tau_c": 0.001, "strain_equil": 0.3, "strain_sample": 15, "seed": 5},
    "sweep": {"product": [{"phi": [0.70, 0.72, 0.74, 0.76]}]},
    "run": {"checkpoint_interval_s": 0.2, "slurm": {"array_throttle": 4, "partition": "ci"}}})");
  const fs::path ws = d / "ws";
  const std::string run = jamflow_command("run " + (d / "c.json").string() + " --workspace " + ws.string() +
                                          " --executor slurm --slurm-opt=--time=10");
  auto r = run_command(run + " --no-wait");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jobs = read_json(ws / "slurm/jobs.json")["jobs"];
  ASSERT_EQ(jobs.size(), 1u);
  const std::string job = jobs[0]["job_id"];
  const fs::path dir = jobs[0]["dir"].get<std::string>();
  const std::string script = read_text(dir / "job.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-3%4"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --partition=ci"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --time=10"), std::string::npos) << script;
  ASSERT_EQ(jobs[0]["tasks"].size(), 4u);
  const std::string victim = jobs[0]["tasks"][0][0];

  // Cancel task 0 once it has written a checkpoint (SLURM sends SIGTERM; the worker checkpoints).
  ASSERT_TRUE(eventually([&] {
    return fs::exists(ws / "runs" / victim / "checkpoint.h5") || fs::exists(ws / "runs" / victim / "summary.json");
  }, 90)) << "task " << job << "_0 never checkpointed: " << squeue_state(job + "_0");
  ASSERT_FALSE(fs::exists(ws / "runs" / victim / "summary.json")) << "the run finished before it could be cancelled";
  ASSERT_EQ(run_command("scancel " + job + "_0").exit_code, 0);
  auto st = run_command(jamflow_command("status --workspace " + ws.string()));
  EXPECT_NE(st.out.find("slurm jobs " + job), std::string::npos) << st.out;
  ASSERT_TRUE(eventually([&] { return queue_empty(job); }, 120)) << run_command("squeue -t all").out;
  EXPECT_EQ(squeue_state(job + "_0"), "CANCELLED");
  EXPECT_FALSE(fs::exists(ws / "runs" / victim / "summary.json"));
  EXPECT_TRUE(fs::exists(ws / "runs" / victim / "checkpoint.h5"));

  const auto status = nlohmann::json::parse(run_command(jamflow_command("status --json --workspace " + ws.string())).out);
  EXPECT_EQ(status["counts"]["done"], 3);
  EXPECT_EQ(status["counts"]["planned"], 1);
  EXPECT_EQ(status["slurm"]["squeue"], "ok");
  for (const auto& row : status["runs"])
    if (row["id"] == victim) {
      EXPECT_EQ(row["slurm"], job + "_0 CANCELLED");
      EXPECT_TRUE(row["checkpoint"].get<bool>());
    }

  // The second submission holds only the cancelled run, and resumes it.
  r = run_command(run);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("submitted 1 run(s) as SLURM array job"), std::string::npos) << r.err;
  const auto attempts = read_json(ws / "runs" / victim / "attempts.json");
  ASSERT_EQ(attempts.size(), 2u) << attempts.dump();
  EXPECT_FALSE(attempts[0].contains("outcome") && attempts[0]["outcome"] == "done");
  EXPECT_TRUE(attempts[1]["resumed"].get<bool>());
  EXPECT_EQ(attempts[1]["outcome"], "done");
  const auto final_status = nlohmann::json::parse(run_command(jamflow_command("status --json --workspace " + ws.string())).out);
  EXPECT_EQ(final_status["counts"]["done"], 4);
}

TEST(Slurm, BundlesThreeShortRunsPerArrayTask) {
  if (!g_skip_reason.empty()) GTEST_SKIP() << g_skip_reason;
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "bundled", "description": "six short runs, three per array task",
    "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01},
    "sweep": {"product": [{"phi": [0.80, 0.81, 0.82]}, {"e": [0.9, 0.5]}]},
    "run": {"slurm": {"bundle": 3, "array_throttle": 2, "partition": "ci"}}})");
  const fs::path ws = d / "ws", local = d / "local";
  auto r = run_command(jamflow_command("run " + (d / "c.json").string() + " --workspace " + ws.string() +
                                       " --executor slurm --slurm-opt=--time=10"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto jobs = read_json(ws / "slurm/jobs.json")["jobs"];
  ASSERT_EQ(jobs.size(), 1u);
  const std::string job = jobs[0]["job_id"];
  const fs::path dir = jobs[0]["dir"].get<std::string>();
  EXPECT_NE(read_text(dir / "job.sbatch").find("#SBATCH --array=0-1%2"), std::string::npos) << read_text(dir / "job.sbatch");
  ASSERT_EQ(jobs[0]["tasks"].size(), 2u) << jobs.dump();
  for (const auto& t : jobs[0]["tasks"]) EXPECT_EQ(t.size(), 3u) << jobs.dump();
  // Exactly two array tasks ran: one output file each, and the scheduler knows no third.
  EXPECT_TRUE(fs::exists(dir / ("task-" + job + "_0.out")));
  EXPECT_TRUE(fs::exists(dir / ("task-" + job + "_1.out")));
  EXPECT_FALSE(fs::exists(dir / ("task-" + job + "_2.out")));
  EXPECT_EQ(squeue_state(job + "_0"), "COMPLETED");
  EXPECT_EQ(squeue_state(job + "_1"), "COMPLETED");

  const auto status = nlohmann::json::parse(run_command(jamflow_command("status --json --workspace " + ws.string())).out);
  EXPECT_EQ(status["total"], 6);
  EXPECT_EQ(status["counts"]["done"], 6);

  // The same campaign executed locally gives the same runs with the same physics, bit for bit.
  r = run_command(jamflow_command("run " + (d / "c.json").string() + " --workspace " + local.string() + " --jobs 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(local / "runs")) {
    const std::string id = e.path().filename().string();
    ASSERT_TRUE(fs::exists(ws / "runs" / id / "summary.json")) << "run " << id << " is not done on SLURM";
    EXPECT_EQ(physics_of(read_json(ws / "runs" / id / "summary.json")), physics_of(read_json(e.path() / "summary.json")))
        << "run " << id;
    EXPECT_EQ(read_json(ws / "runs" / id / "attempts.json").size(), 1u) << "run " << id << " ran more than once";
    ++compared;
  }
  EXPECT_EQ(compared, 6u);
}
