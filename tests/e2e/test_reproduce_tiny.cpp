// `jamflow reproduce-paper --scale tiny` end to end: the shipped tiny campaigns run, the
// report is written, every figure CSV parses with the documented columns, PNGs exist when
// gnuplot does, and every fitted value equals `jamflow fit` on the saved table.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fits/fits.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using jamflow::testing::jamflow_command;
using jamflow::testing::run_command;

const std::vector<std::string> kFigures = {
    "P_hard", "P_elastic", "grad_snap_mono_e0.99", "grad_snap_mono_e0.999",
    "grad_snap_mono_e0.9999", "eta_hard", "eta_elastic", "fig_Z", "T", "P_eta_poly_wide",
    "P_eta_poly_e0.9", "P_eta_poly_log_e0.9", "scale_P_eta", "P_eta_poly_e0.1",
    "P_eta_poly_e0.99", "P_eta_poly_e0.998", "P_eta_poly_log_e0.998", "phase",
    "tauE_poly_elastic", "tauw_poly_elastic"};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One test, one process: gtest_discover_tests runs each TEST in its own process, and the
// campaign run is the expensive part, so the checks below share a single reproduce-paper.
void check_exit_code_and_output(const fs::path& out_, const jamflow::testing::CommandResult& result_);
void check_figures(const fs::path& out_);
void check_fits_equal_jamflow_fit(const fs::path& out_);
void check_report_again(const fs::path& out_);

TEST(ReproducePaper, TinyScaleEndToEnd) {
  const fs::path out =
      fs::temp_directory_path() / ("jamflow-reproduce-tiny-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto result =
      run_command(jamflow_command("reproduce-paper --scale tiny --jobs 2 --out " + out.string()));
  {
    SCOPED_TRACE("exit code and output");
    check_exit_code_and_output(out, result);
  }
  {
    SCOPED_TRACE("figure files");
    check_figures(out);
  }
  {
    SCOPED_TRACE("fits equal jamflow fit");
    check_fits_equal_jamflow_fit(out);
  }
  {
    SCOPED_TRACE("report again");
    check_report_again(out);
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(out);
}

void check_exit_code_and_output(const fs::path& out_, const jamflow::testing::CommandResult& result_) {
  ASSERT_TRUE(fs::exists(out_ / "fits.json")) << result_.err;
  const auto fits = nlohmann::json::parse(slurp(out_ / "fits.json"));
  // 1 exactly when a run or a fit failed (DESIGN.md §6); the report is written either way.
  bool any_failed = false;
  for (const auto& [key, entry] : fits.items()) any_failed |= entry.contains("error");
  for (const auto& run : fs::directory_iterator(out_ / "workspace" / "runs"))
    any_failed |= fs::exists(run.path() / "failure.json");
  EXPECT_EQ(result_.exit_code, any_failed ? 1 : 0) << result_.err;
  // It ends with the fitted-values table and the path of the report.
  EXPECT_NE(result_.out.find("| quantity | e | ours |"), std::string::npos);
  EXPECT_NE(result_.out.find("report: " + (out_ / "report.html").string()), std::string::npos);
}

void check_figures(const fs::path& out_) {
  for (const char* f : {"report.md", "report.html", "fits.json", "fitted_values.csv"})
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
  const std::vector<std::string> columns = {"panel", "kind", "series", "N", "e", "tau_c", "phi",
                                            "seed", "x", "x_err", "y", "y_err", "size", "run_id"};
  const bool gnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  for (const auto& stem : kFigures) {
    const auto csv = out_ / "figures" / (stem + ".csv");
    ASSERT_TRUE(fs::exists(csv)) << stem;
    const auto t = jamflow::fits::Table::read_csv_file(csv.string());
    EXPECT_EQ(t.columns, columns) << stem;
    // A figure has points whenever its campaign has a done run (a failed run leaves a
    // partial figure, marked so in the report).
    const auto runs = jamflow::fits::Table::read_csv_file(
        (out_ / "tables" / (stem + "-tiny.csv")).string());
    if (stem != "phase") {
      EXPECT_EQ(t.rows.empty(), runs.rows.empty()) << stem;
    }
    for (const auto& r : t.rows) ASSERT_EQ(r.size(), columns.size()) << stem;
    EXPECT_TRUE(fs::exists(out_ / "figures" / (stem + ".gp"))) << stem;
    if (gnuplot) {
      EXPECT_GT(fs::file_size(out_ / "figures" / (stem + ".png")), 1000u) << stem;
      EXPECT_TRUE(fs::exists(out_ / "figures" / (stem + ".svg"))) << stem;
    }
  }
  const std::string html = slurp(out_ / "report.html");
  if (gnuplot) {
    EXPECT_NE(html.find("src=\"data:image/png;base64,"), std::string::npos);
  }
  EXPECT_NE(slurp(out_ / "report.md").find("Reduced fidelity (tiny scale"), std::string::npos);
}

void check_fits_equal_jamflow_fit(const fs::path& out_) {
  const auto fits = nlohmann::json::parse(slurp(out_ / "fits.json"));
  int compared = 0;
  for (const auto& [key, entry] : fits.items()) {
    if (!entry.contains("result")) continue;
    std::string cmd = entry["command"].get<std::string>();
    ASSERT_EQ(cmd.rfind("jamflow fit ", 0), 0u) << cmd;
    cmd = "cd " + out_.string() + " && " + jamflow_command(cmd.substr(8));
    const auto r = run_command(cmd);
    ASSERT_EQ(r.exit_code, 0) << key << ": " << r.err;
    const auto mine = nlohmann::json::parse(r.out);
    for (const auto& [name, v] : entry["result"].items())
      if (v.is_object() && v.contains("value") && v["value"].is_number()) {
        EXPECT_EQ(mine[name]["value"], v["value"]) << key << " " << name;
        EXPECT_EQ(mine[name]["err"], v["err"]) << key << " " << name;
        ++compared;
      }
  }
  EXPECT_GT(compared, 0) << "no fit succeeded on the tiny scale";
}

void check_report_again(const fs::path& out_) {
  const fs::path again = out_.string() + "-again";
  const auto r = run_command(jamflow_command("report --workspace " + (out_ / "workspace").string() +
                                             " --out " + again.string()));
  EXPECT_LE(r.exit_code, 1) << r.err;
  for (const auto& stem : kFigures)
    EXPECT_EQ(slurp(again / "figures" / (stem + ".csv")), slurp(out_ / "figures" / (stem + ".csv")))
        << stem;
  EXPECT_EQ(slurp(again / "fits.json"), slurp(out_ / "fits.json"));
  fs::remove_all(again);
}

}  // namespace
