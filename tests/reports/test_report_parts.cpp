// The small pieces of reports/: the τ_ω* = 0.01 crossing, CSV quoting, base64, theory domains.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/core.h>

#include "fits/theory.hpp"
#include "reports/campaign_data.hpp"
#include "reports/figure_catalog.hpp"

#include "reports/figure_table.hpp"
#include "reports/fit_plan.hpp"
#include "reports/phase_diagram.hpp"
#include "reports/report_document.hpp"
#include "reports/run_statistics.hpp"
#include "reports/theory_curves.hpp"

namespace {

using namespace jamflow::reports;

jamflow::fits::Table tau_table(std::vector<std::vector<std::string>> rows) {
  jamflow::fits::Table t;
  t.columns = {"e", "phi", "tau_omega_star"};
  t.rows = std::move(rows);
  return t;
}

TEST(PhaseDiagram, TauOmegaCrossingInterpolatesLogTauOmegaInPhi) {
  std::string note;
  // ln(0.1/0.01) = -ln(0.001/0.01): the crossing is half-way between 0.80 and 0.82.
  auto t = tau_table({{"0.9", "0.82", "0.001"}, {"0.9", "0.8", "0.1"}, {"0.99", "0.8", "5"}});
  auto phi = tau_omega_crossing(t, 0.9, note);
  ASSERT_TRUE(phi);
  EXPECT_NEAR(*phi, 0.81, 1e-12);
  EXPECT_FALSE(tau_omega_crossing(t, 0.99, note));
  EXPECT_EQ(note, "fewer than two tau_omega* points");
  auto above = tau_table({{"0.99", "0.8", "5"}, {"0.99", "0.84", "0.5"}});
  EXPECT_FALSE(tau_omega_crossing(above, 0.99, note));
  EXPECT_EQ(note, "tau_omega* > 0.01 on the whole grid (phi <= 0.84)");
}

TEST(FigureTable, CsvQuotesLegendsWithCommasAndGnuplotBlocksFollowSeries) {
  FigureTable t;
  FigureRow r;
  r.panel = "a";
  r.kind = "data";
  r.series = "e=0.9, tau_c*=0.001";
  r.x = 0.8;
  r.y = 2;
  r.y_err = 0.5;
  t.rows.push_back(r);
  r.series = "P_Q*";
  r.kind = "theory";
  r.y_err.reset();
  t.rows.push_back(r);
  EXPECT_EQ(t.to_csv(),
            "panel,kind,series,N,e,tau_c,phi,seed,x,x_err,y,y_err,size,run_id\n"
            "a,data,\"e=0.9, tau_c*=0.001\",,,,,,0.8,,2,0.5,,\n"
            "a,theory,P_Q*,,,,,,0.8,,2,,,\n");
  EXPECT_EQ(t.block_index("a", "P_Q*"), 1);
  EXPECT_EQ(t.to_gnuplot_data(),
            "# panel a series e=0.9, tau_c*=0.001\n0.8 2 0.5 0 0\n\n\n"
            "# panel a series P_Q*\n0.8 2 0 0 0\n\n");
}

TEST(ReportDocument, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(TheoryCurves, ScalingFormsStopAtTheirDivergence) {
  const CurveParams p = {{"phi_max", 0.841}, {"A", 1.682}, {"phi_J", 0.8525}, {"a", 0.07}};
  EXPECT_NEAR(*theory_value("P_d", 0.8, 0.9, p), 1.682 / 0.041, 1e-12);
  EXPECT_FALSE(theory_value("P_d", 0.845, 0.9, p));
  EXPECT_NEAR(*theory_value("P_J", 0.8, 0.9, p), 0.07 / (0.0525 * 0.0525), 1e-9);
  EXPECT_FALSE(theory_value("eta_d", 0.8, 0.9, p));  // B missing
  EXPECT_FALSE(theory_value("eta_L", 0.72, 1, {}));  // past phi_eta = 0.71
  EXPECT_NEAR(*theory_value("P4_inelastic", 0.3, 1.0, {}), *theory_value("P4", 0.3, 1, {}), 1e-12);
}

TEST(FitPlan, NearestBelowPicksTheClosestAdmissibleValue) {
  EXPECT_EQ(*nearest_below({0.84, 0.845, 0.85, 0.855}, 0.8525, 0.8525), 0.85);
  EXPECT_FALSE(nearest_below({0.86}, 0.8525, 0.8525));
}

// At reduced scales the OH forms hold only in the last ~0.02 below φ_J, and the automatic
// window (p(χ²) ≥ 0.01 on ≥ 5 points) can find nothing: the report's OH fit must then fall back
// to the OH range below φ_J, say so, and still locate φ_J. The data: the OH forms with φ_J =
// 0.8525, a = 0.035, b = 0.0015, times a ±5 % wobble against 0.5 % error bars (χ²/dof ≫ 1 on
// every window, so every automatic window fails).
TEST(FitPlan, OhFitFallsBackToTheRangeBelowPhiJWhenNoAutomaticWindowPasses) {
  const FigureSpec* spec = find_figure("P_eta_poly_e0.99");
  ASSERT_NE(spec, nullptr);
  CampaignData data;
  data.name = "P_eta_poly_e0.99-quick";
  data.table.columns = {"tau_c", "phi", "P_star", "P_star_err", "eta_star", "eta_star_err"};
  int k = 0;
  for (double phi : {0.70, 0.75, 0.78, 0.80, 0.815, 0.825, 0.835, 0.84, 0.845, 0.85}) {
    const double wobble = 1 + 0.05 * (k++ % 2 ? 1 : -1);
    const double P = jamflow::fits::theory::P_J_star(phi, 0.8525, 0.035) * wobble;
    const double eta = jamflow::fits::theory::eta_J_star(phi, 0.8525, 0.0015) * wobble;
    data.table.rows.push_back({"3.51e-05", fmt::format("{}", phi), fmt::format("{}", P),
                               fmt::format("{}", 0.005 * P), fmt::format("{}", eta),
                               fmt::format("{}", 0.005 * eta)});
  }
  auto fits = plan_fits(*spec, data);
  run_fits(fits, data.table);
  const FitRecord* oh = nullptr;
  for (const auto& f : fits)
    if (f.key == "P_eta_poly_e0.99/P_J+eta_J") oh = &f;
  ASSERT_NE(oh, nullptr);
  EXPECT_TRUE(oh->error.empty()) << oh->error;
  EXPECT_NE(oh->purpose.find("the OH range below phi_J 0.835:0.85"), std::string::npos) << oh->purpose;
  const auto phi_J = oh->param("phi_J");
  ASSERT_TRUE(phi_J);
  // Four points of alternating ±5 % bias move φ_J by ~5 % of the distance to the nearest point.
  EXPECT_NEAR(phi_J->first, 0.8525, 0.002);
}

}  // namespace

TEST(RunStatistics, CoreHoursFromWallTimeAndCpuHoursAsMeasured) {
  using jamflow::campaign::RunRecord;
  using jamflow::campaign::RunState;
  const std::vector<RunRecord> runs = {
      {"a", RunState::done, "c", "", {{"N", 100}, {"threads", 2}}, {{"steps", 10}, {"wall_s", 3600}, {"cpu_s", 5400}}},
      {"b", RunState::done, "c", "", {{"N", 50}}, {{"steps", 4}, {"wall_s", 1800}}},  // written before cpu_s
      {"c", RunState::failed, "c", "overlap", {{"N", 10}}, {{"wall_s", 99}}},
  };
  const RunStatistics s = run_statistics(runs);
  EXPECT_EQ(s.total, 3);
  EXPECT_DOUBLE_EQ(s.particle_steps, 100 * 10 + 50 * 4);
  EXPECT_DOUBLE_EQ(s.core_hours, 2 + 0.5);  // 3600 s × 2 threads, 1800 s × 1
  EXPECT_DOUBLE_EQ(s.cpu_hours, 1.5 + 0.5);
  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_EQ(s.failures[0], "c: overlap");
}
