// `jamflow sim` as a whole command (DESIGN.md §6): JSON on stdout, exit 2 naming key and
// value on bad parameters (nothing written), --out files, SIGTERM → checkpoint and exit 143.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/command.hpp"

using jamflow::testing::jamflow_command;
using jamflow::testing::run_command;
namespace fs = std::filesystem;

namespace {
const std::string quick = "--set N=128 --set tau_c=0.005 --set strain_equil=0.2 --set strain_sample=0.3";
}

TEST(CliSim, PrintsTheSummaryJson) {
  const auto r = run_command(jamflow_command("sim " + quick + " --set dispersity=mono --set phi=0.6"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "done");
  EXPECT_EQ(j["parameters"]["dispersity"], "mono");
  for (const char* key : {"zeta", "t_c", "gamma_dot", "steps", "strain", "wall_s", "cpu_s", "particle_steps_per_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"P_star", "eta_star", "T", "T_star", "Z", "pressure", "shear_stress", "viscosity", "omega",
                          "collision_rate", "tau_E_star", "tau_cE_star", "tau_omega_star", "tau_c_omega_star"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].contains("mean") && j[key].contains("err")) << key;
  }
  EXPECT_TRUE(r.err.empty()) << "progress must go to a terminal only: " << r.err;
}

TEST(CliSim, BadParameterIsExitTwoNamingKeyAndValue) {
  const fs::path dir = fs::temp_directory_path() / "jamflow-cli-sim-bad";
  fs::remove_all(dir);
  const auto r = run_command(jamflow_command("sim --set phi=1.3 --out " + dir.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("phi"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1.3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));  // nothing on disk changed
  const auto unknown = run_command(jamflow_command("sim --set frobnicate=3"));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("frobnicate"), std::string::npos) << unknown.err;
}

TEST(CliSim, ParamsFileAndOverridesWriteTheRunFiles) {
  const fs::path dir = fs::temp_directory_path() / "jamflow-cli-sim-out";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "params.json");
    f << R"({"N": 128, "phi": 0.7, "tau_c": 0.005, "strain_equil": 0.2, "strain_sample": 0.3, "seed": 9})";
  }
  const auto r = run_command(jamflow_command("sim " + (dir / "params.json").string() + " --set seed=4 --out " +
                                             (dir / "run").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["parameters"]["seed"], 4);
  EXPECT_TRUE(fs::exists(dir / "run" / "result.h5"));
  EXPECT_TRUE(fs::exists(dir / "run" / "summary.json"));
  fs::remove_all(dir);
}

TEST(CliSim, SigtermCheckpointsAndExits143) {
  const fs::path dir = fs::temp_directory_path() / "jamflow-cli-sim-term";
  fs::remove_all(dir);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c",
          (std::string("exec ") + JAMFLOW_BINARY + " sim --set N=400 --set strain_sample=1000 --out " + dir.string() +
           " >/dev/null 2>&1")
              .c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is past its preparation, i.e. sheared steps are being taken.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}
