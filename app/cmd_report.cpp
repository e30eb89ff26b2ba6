// `jamflow report` and `jamflow reproduce-paper`: the short chains campaign → report
// (DESIGN.md §5). reproduce-paper runs the shipped campaigns of a scale (resumable: finished
// runs are skipped, interrupted ones continue from their checkpoints), then writes the report.

#include <fmt/core.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "campaign/campaign.hpp"
#include "commands.hpp"
#include "reports/report.hpp"

namespace jamflow::app {
namespace {

namespace fs = std::filesystem;

fs::path campaigns_dir() {
  if (const char* env = std::getenv("JAMFLOW_CAMPAIGNS_DIR"); env && *env) return env;
  return JAMFLOW_CAMPAIGNS_DIR;
}

int report_into(const std::string& workspace, const std::string& out, const std::string& scale,
                const char* who) {
  if (!fs::is_directory(workspace)) {
    fmt::print(stderr, "jamflow {}: workspace {} does not exist (--workspace)\n", who, workspace);
    return 2;
  }
  try {
    const int rc = reports::write_report({workspace, out, scale});
    fmt::print("{}", reports::fitted_values_text(out));
    fmt::print("\nreport: {}\n", (fs::path(out) / "report.html").string());
    if (rc != 0) fmt::print(stderr, "jamflow {}: some fits failed; fits.json says why\n", who);
    return rc;
  } catch (const std::exception& e) {
    fmt::print(stderr, "jamflow {}: {}\n", who, e.what());
    return 1;
  }
}

}  // namespace

int cmd_report(const ReportOptions& o) { return report_into(o.workspace, o.out, "", "report"); }

int cmd_reproduce_paper(const ReproduceOptions& o) {
  const fs::path file = campaigns_dir() / (o.scale + ".json");
  if (!fs::exists(file)) {
    fmt::print(stderr, "jamflow reproduce-paper: no campaign file {} for --scale {} (set "
                       "JAMFLOW_CAMPAIGNS_DIR to the campaigns/ folder)\n", file.string(), o.scale);
    return 2;
  }
  std::vector<campaign::Campaign> campaigns;
  try {
    campaigns = campaign::load_campaigns(file);
  } catch (const campaign::InputError& e) {
    for (const auto& p : e.problems)
      fmt::print(stderr, "{}: {}: {} ({})\n", p.file, p.pointer, p.message, p.value);
    return 2;
  }
  std::set<std::string> ids;
  size_t listed = 0;
  for (const auto& c : campaigns)
    for (const auto& r : c.runs) ids.insert(r.id), ++listed;
  fmt::print(stderr, "reproduce-paper: scale {}, {} campaigns, {} runs ({} distinct), workspace {}\n",
             o.scale, campaigns.size(), listed, ids.size(), o.workspace);
  std::fflush(stderr);

  campaign::ExecuteOptions ex;
  ex.jobs = o.jobs;
  ex.executor = o.executor;
  int rc = 0;
  try {
    rc = campaign::execute(campaigns, o.workspace, ex);
  } catch (const campaign::InputError& e) {
    for (const auto& p : e.problems)
      fmt::print(stderr, "{}: {}: {} ({})\n", p.file, p.pointer, p.message, p.value);
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "jamflow reproduce-paper: {}\n", e.what());
    return 1;
  }
  if (rc == 130 || rc == 143) {
    fmt::print(stderr, "reproduce-paper: interrupted; run the same command again to continue\n");
    return rc;
  }
  if (rc != 0) fmt::print(stderr, "reproduce-paper: some runs failed; the report shows what is done\n");
  fmt::print(stderr, "reproduce-paper: writing the report into {}\n", o.out);
  const int report_rc = report_into(o.workspace, o.out, o.scale, "reproduce-paper");
  return rc != 0 ? rc : report_rc;
}

}  // namespace jamflow::app
