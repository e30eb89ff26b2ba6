// `jamflow fit` as a whole command: a CSV written by the test, the JSON parsed and checked,
// --out and --plot-data files, and the exit codes 0 (fit), 1 (fit failed), 2 (bad input).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fits/theory.hpp"
#include "support/command.hpp"
#include "synthetic.hpp"

using jamflow::testing::jamflow_command;
using jamflow::testing::run_command;
using namespace jamflow::fits::testing;
namespace th = jamflow::fits::theory;
namespace fs = std::filesystem;

namespace {

class CmdFit : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("jamflow-cmd-fit-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    // Two restitutions in one table: e = 0.9 follows the OH law, e = 0.5 is noise-free junk.
    Rng rng(61);
    const auto phi = grid(0.80, 0.85, 0.0025);
    std::ofstream out(dir / "table.csv");
    out << "id,e,phi,P_star,P_star_err\n";
    for (std::size_t i = 0; i < phi.size(); ++i) {
      const double y = th::P_J_star(phi[i], 0.8525, 0.07);
      out << fmt::format("r{},0.9,{},{},{}\n", i, phi[i], y * (1 + 0.03 * rng.normal()), 0.03 * y);
      out << fmt::format("s{},0.5,{},1,0.1\n", i, phi[i]);
    }
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string table() const { return (dir / "table.csv").string(); }
  fs::path dir;
};

}  // namespace

TEST_F(CmdFit, FitsAndWritesOutAndPlotData) {
  const auto out = dir / "fit.json";
  const auto plot = dir / "curve.csv";
  const auto r = run_command(jamflow_command(
      fmt::format("fit {} --model P_J --where e=0.9 --window 0.8:0.85 --out {} --plot-data {}",
                  table(), out.string(), plot.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"], "P_J");
  EXPECT_EQ(j["n_points"], 21);
  EXPECT_TRUE(within(j["phi_J"], 0.8525)) << j.dump();
  EXPECT_TRUE(within(j["a"], 0.07)) << j.dump();
  EXPECT_EQ(j["window"], nlohmann::json({0.8, 0.85}));
  EXPECT_TRUE(j.contains("chi2_dof"));
  std::ifstream f(out);
  EXPECT_EQ(nlohmann::json::parse(f), j);  // --out holds what stdout printed
  std::ifstream p(plot);
  std::string header, line;
  std::getline(p, header);
  EXPECT_EQ(header, "phi,P_star");
  int lines = 0;
  while (std::getline(p, line)) ++lines;
  EXPECT_EQ(lines, 200);
  EXPECT_FALSE(fs::exists(dir / "fit.json.tmp"));
}

TEST_F(CmdFit, FixTiedPrefactorSyntax) {
  const auto r = run_command(jamflow_command(
      fmt::format("fit {} --model P_d --where e=0.9 --window 0.8:0.83 --fix A=2*phi_max", table())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["A"]["tied"], "2*phi_max");
}

TEST_F(CmdFit, FitFailureExitsOne) {
  // Two points for two parameters.
  const auto r = run_command(jamflow_command(
      fmt::format("fit {} --model P_J --where e=0.9 --window 0.8475:0.85", table())));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("too few points"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CmdFit, BadInputExitsTwoAndNamesIt) {
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"--model P_X", "P_X"},
      {"--model P_J --y nope", "nope"},
      {"--model P_J --window 0.8-0.85", "--window"},
      {"--model P_J --window 0.85:0.8", "--window"},
      {"--model P_J --fix phi_J", "--fix"},
      {"--model P_J --fix phi_J=abc", "abc"},
      {"--model P_J --where e", "--where"},
      {"--model P_J --where e=0.7", "e=0.7"},
      {"--model P_J --where f=0.9", "'f'"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(jamflow_command(fmt::format("fit {} {}", table(), c.args)));
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << ": " << r.err;
  }
  const auto missing = run_command(jamflow_command("fit /nonexistent/t.csv --model P_J"));
  EXPECT_EQ(missing.exit_code, 2);
  std::ofstream(dir / "ragged.csv") << "phi,P_star\n0.8,1,2\n";
  const auto ragged = run_command(jamflow_command(fmt::format("fit {} --model P_J", (dir / "ragged.csv").string())));
  EXPECT_EQ(ragged.exit_code, 2);
  EXPECT_NE(ragged.err.find("ragged.csv"), std::string::npos) << ragged.err;
}
