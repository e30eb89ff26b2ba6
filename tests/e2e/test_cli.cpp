// The command line's contract (DESIGN.md §6): help, version, and bad input -> exit 2.

#include <gtest/gtest.h>

#include "support/command.hpp"

using jamflow::testing::jamflow_command;
using jamflow::testing::run_command;

TEST(Cli, HelpListsEverySubcommand) {
  auto r = run_command(jamflow_command("--help"));
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"sim", "run", "plan", "status", "table", "fit", "report", "reproduce-paper"})
    EXPECT_NE(r.out.find(sub), std::string::npos) << "--help does not list " << sub;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"sim", "run", "plan", "status", "table", "fit", "report", "reproduce-paper"}) {
    auto r = run_command(jamflow_command(std::string(sub) + " --help"));
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << ": " << r.out;
  }
}

TEST(Cli, VersionNamesCommitAndBuildType) {
  auto r = run_command(jamflow_command("--version"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("jamflow 0."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("commit"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("build"), std::string::npos) << r.out;
}

TEST(Cli, UnknownSubcommandIsBadInput) {
  auto r = run_command(jamflow_command("frobnicate"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
}

TEST(Cli, UnknownOptionIsBadInput) {
  auto r = run_command(jamflow_command("status --no-such-option"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
}

TEST(Cli, NoSubcommandIsBadInput) {
  auto r = run_command(jamflow_command(""));
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, BadOptionValueIsBadInput) {
  auto r = run_command(jamflow_command("reproduce-paper --scale huge"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("huge"), std::string::npos) << r.err;
}

// threads > 1 on a box too small to repay them runs, with a note on stderr (not an error).
TEST(Cli, SimNotesThreadsASmallBoxDoesNotRepay) {
  const std::string run = "sim --set N=64 --set strain_equil=0 --set strain_sample=0.1 --set threads=";
  auto two = run_command(jamflow_command(run + "2"));
  EXPECT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.err.find("note: threads = 2 at N = 64"), std::string::npos) << two.err;
  auto one = run_command(jamflow_command(run + "1"));
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.err.find("note:"), std::string::npos) << one.err;
  // The note's claim: the trajectory is the one-thread one, so T (a mean over it) has its bits.
  auto block = [](const std::string& out, const std::string& key) {
    const auto at = out.find("\"" + key + "\": {");
    return at == std::string::npos ? std::string() : out.substr(at, out.find('}', at) - at);
  };
  EXPECT_FALSE(block(one.out, "T").empty()) << one.out;
  EXPECT_EQ(block(one.out, "T"), block(two.out, "T"));
  EXPECT_EQ(block(one.out, "Z"), block(two.out, "Z"));
}
