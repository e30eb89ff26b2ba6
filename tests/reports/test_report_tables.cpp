// Figure tables, fits.json and the report text for a workspace written by hand: exact rows.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "campaign/campaign.hpp"
#include "fits/fits.hpp"
#include "reports/atomic_file.hpp"
#include "reports/report.hpp"
#include "synthetic_workspace.hpp"

namespace {

using jamflow::testing::SyntheticWorkspace;
namespace fs = std::filesystem;

std::vector<std::string> lines_of_kind(const fs::path& csv, const std::string& kind) {
  std::ifstream in(csv);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line))
    if (line.find("," + kind + ",") != std::string::npos) out.push_back(line);
  return out;
}

nlohmann::json poly(double phi, double tau) {
  return {{"N", 64}, {"dispersity", "bi"}, {"e", 0.9}, {"phi", phi}, {"tau_c", tau}};
}

struct ReportOut {
  explicit ReportOut(const std::string& tag)
      : dir(fs::temp_directory_path() / ("jamflow-report-out-" + tag + std::to_string(::getpid()))) {
    fs::remove_all(dir);
  }
  ~ReportOut() { fs::remove_all(dir); }
  fs::path dir;
};

TEST(ReportTables, SeriesFigureRowsAreExactlyTheRuns) {
  SyntheticWorkspace ws("series");
  const auto a = ws.add_done_run(poly(0.80, 1.11e-3), {{"P_star", {25.5, 0.5}}, {"eta_star", {60, 2}}});
  const auto b = ws.add_done_run(poly(0.82, 1.11e-3), {{"P_star", {40, 1}}, {"eta_star", {100, 4}}});
  const auto c = ws.add_done_run(poly(0.80, 1.11e-4), {{"P_star", {30, 0.75}}, {"eta_star", {70, 3}}});
  const auto d = ws.add_planned_run(poly(0.84, 1.11e-4));
  ws.add_campaign("P_eta_poly_e0.9-quick", {a, b, c, d}, "three of four runs done");
  ReportOut out("series");
  jamflow::reports::write_report({ws.dir(), out.dir, "quick", false});

  const auto rows = lines_of_kind(out.dir / "figures/P_eta_poly_e0.9.csv", "data");
  // Softest tau_c* first (as the paper's insets), then phi ascending; panel a P*, b eta*.
  const std::vector<std::string> expected = {
      "a,data,tau_c*=0.00111,64,0.9,0.00111,0.8,1,0.8,,25.5,0.5,," + a,
      "a,data,tau_c*=0.00111,64,0.9,0.00111,0.82,1,0.82,,40,1,," + b,
      "a,data,tau_c*=0.000111,64,0.9,0.000111,0.8,1,0.8,,30,0.75,," + c,
      "b,data,tau_c*=0.00111,64,0.9,0.00111,0.8,1,0.8,,60,2,," + a,
      "b,data,tau_c*=0.00111,64,0.9,0.00111,0.82,1,0.82,,100,4,," + b,
      "b,data,tau_c*=0.000111,64,0.9,0.000111,0.8,1,0.8,,70,3,," + c};
  EXPECT_EQ(rows, expected);

  std::ifstream csv(out.dir / "figures/P_eta_poly_e0.9.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "panel,kind,series,N,e,tau_c,phi,seed,x,x_err,y,y_err,size,run_id");

  // The paper's P_d* (caption of P_eta_poly_e0.9: phi_max = 0.841, A = 2 phi_max) is drawn
  // from the lowest phi of the data.
  const auto paper = lines_of_kind(out.dir / "figures/P_eta_poly_e0.9.csv", "paper");
  ASSERT_FALSE(paper.empty());
  EXPECT_EQ(paper.front(), fmt::format("a,paper,\"paper P_d* (phi_max=0.841, A=1.682)\",,,,0.8,,0.8,,{},,,",
                                       2 * 0.841 / (0.841 - 0.8)));

  // The saved table is exactly `jamflow table --campaign NAME`.
  jamflow::campaign::WorkspaceReader reader(ws.dir());
  EXPECT_EQ(jamflow::reports::read_file(out.dir / "tables/P_eta_poly_e0.9-quick.csv"),
            jamflow::campaign::table_csv(reader, "P_eta_poly_e0.9-quick"));

  const std::string md = jamflow::reports::read_file(out.dir / "report.md");
  EXPECT_NE(md.find("### Figure P_eta_poly_e0.9\n\nStatus: partial: 3 of 4 runs done."), std::string::npos);
  EXPECT_NE(md.find("Reduced fidelity (quick scale"), std::string::npos);
  EXPECT_NE(md.find("### Figure T\n\nStatus: no runs: its campaign is not in the workspace."),
            std::string::npos);
  EXPECT_NE(md.find("may differ from the paper's by a constant factor"), std::string::npos);
  const std::string html = jamflow::reports::read_file(out.dir / "report.html");
  EXPECT_NE(html.find("<h3>Figure P_eta_poly_e0.9</h3>"), std::string::npos);
}

TEST(ReportTables, RatioPanelPropagatesBothErrors) {
  SyntheticWorkspace ws("ratio");
  const auto id = ws.add_done_run({{"N", 64}, {"dispersity", "mono"}, {"e", 0.999}, {"phi", 0.5},
                                   {"tau_c", 1.11e-3}},
                                  {{"Z", {2, 0.1}}, {"tau_cE_star", {2.2, 0.2}}});
  ws.add_campaign("fig_Z-tiny", {id});
  ReportOut out("ratio");
  jamflow::reports::write_report({ws.dir(), out.dir, "", false});
  const auto rows = lines_of_kind(out.dir / "figures/fig_Z.csv", "data");
  const double r = 2.2 / 2;
  const double err = std::abs(2.2 / 2.0) * std::hypot(0.2 / 2.2, 0.1 / 2.0);
  EXPECT_EQ(rows, (std::vector<std::string>{
                      "a,data,tau_c*=0.00111,64,0.999,0.00111,0.5,1,0.5,,2,0.1,," + id,
                      fmt::format("b,data,tau_c*=0.00111,64,0.999,0.00111,0.5,1,0.5,,{},{},,{}", r, err, id)}));
}

TEST(ReportTables, FitsJsonEqualsFitOnTheSavedTable) {
  SyntheticWorkspace ws("fits");
  // P* and eta* on the -1 forms with phi_max = 0.845, A = 1.7, B = 6, 2% errors and a fixed
  // +-1% alternation so the fit is not exact.
  std::vector<std::string> ids;
  int k = 0;
  for (double phi : {0.70, 0.72, 0.74, 0.76, 0.78, 0.80, 0.81, 0.82}) {
    const double s = (k++ % 2 ? 1.01 : 0.99);
    const double P = s * 1.7 / (0.845 - phi), eta = s * 6 / (0.845 - phi);
    ids.push_back(ws.add_done_run(poly(phi, 1.11e-4), {{"P_star", {P, 0.02 * P}},
                                                       {"eta_star", {eta, 0.02 * eta}}}));
  }
  ws.add_campaign("P_eta_poly_e0.9-quick", ids);
  ReportOut out("fits");
  jamflow::reports::write_report({ws.dir(), out.dir, "quick", false});

  const auto fits = nlohmann::json::parse(jamflow::reports::read_file(out.dir / "fits.json"));
  const auto& entry = fits.at("P_eta_poly_e0.9/P_d+eta_d");
  ASSERT_TRUE(entry.contains("result")) << entry.dump(2);
  EXPECT_EQ(entry.at("command"),
            "jamflow fit tables/P_eta_poly_e0.9-quick.csv --model 'P_d+eta_d' --where tau_c=0.000111");
  jamflow::fits::FitRequest req;
  req.model = "P_d+eta_d";
  const auto table = jamflow::fits::Table::read_csv_file(
      (out.dir / "tables/P_eta_poly_e0.9-quick.csv").string());
  const auto direct = jamflow::fits::fit(table.where("tau_c", "0.000111"), req);
  for (const char* p : {"phi_max", "A", "B"}) {
    EXPECT_EQ(entry["result"][p]["value"], direct[p]["value"]) << p;
    EXPECT_EQ(entry["result"][p]["err"], direct[p]["err"]) << p;
  }
  EXPECT_NEAR(direct["phi_max"]["value"].get<double>(), 0.845, 0.005);

  // The fitted-values table states the deviation from the paper's phi_max in units of err.
  const std::string values = jamflow::reports::read_file(out.dir / "fitted_values.csv");
  const double v = direct["phi_max"]["value"], e = direct["phi_max"]["err"];
  EXPECT_NE(values.find(fmt::format("\"phi_max\",0.9,\"P_eta_poly_e0.9/P_d+eta_d\",{},{},0.841,{},",
                                    v, e, (v - 0.841) / e)),
            std::string::npos)
      << values;
}

}  // namespace
