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
