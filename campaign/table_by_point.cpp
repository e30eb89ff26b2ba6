// `jamflow table --by-point`: one row per state point, the replicas (seeds) of each combined.
// A run's block-averaging bar cannot see a mode that outlasts the run (a bidisperse mean flow
// bent by composition bands, README "Are the error bars right?"); the seeds' scatter can. So
// each observable's error here is the larger of the two, and χ²/dof of the seeds against their
// own bars says which one it was.
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/table_columns.hpp"

namespace jamflow::campaign {

namespace {

/// The replicas of one observable at one state point.
struct Replicas {
  std::vector<double> mean, err;
};

struct Combined {
  double mean = 0, err = 0, chi2_dof = NAN;
};

/// Plain mean of the seeds (equal weights: the bars may be wrong, which is the point); error
/// max(√Σ err_i² / n, sd / √n); χ² of the seeds about that mean with their bars, over n − 1.
Combined combine(const Replicas& r) {
  const double n = static_cast<double>(r.mean.size());
  Combined c;
  double propagated = 0;
  for (std::size_t i = 0; i < r.mean.size(); ++i) c.mean += r.mean[i] / n, propagated += r.err[i] * r.err[i];
  propagated = std::sqrt(propagated) / n;
  if (r.mean.size() < 2) {
    c.err = propagated;
    return c;
  }
  double ss = 0, chi2 = 0;
  for (std::size_t i = 0; i < r.mean.size(); ++i) {
    const double d = r.mean[i] - c.mean;
    ss += d * d;
    chi2 += r.err[i] > 0 ? d * d / (r.err[i] * r.err[i]) : INFINITY;
  }
  c.err = std::max(propagated, std::sqrt(ss / (n - 1) / n));
  c.chi2_dof = chi2 / (n - 1);
  return c;
}

}  // namespace

std::string table_by_point_csv(const WorkspaceReader& ws, const std::string& campaign_name) {
  using namespace table_columns;
  // A point is every parameter but the seed, and but the predecessor (a continuation's start,
  // which is another run for every seed).
  std::vector<std::string> params;
  for (const auto& k : parameters())
    if (k != "seed" && k != "predecessor") params.push_back(k);
  std::vector<std::string> header = {"campaign", "n_seeds", "seeds"};
  header.insert(header.end(), params.begin(), params.end());
  for (const auto& o : observables()) {
    header.push_back(o);
    header.push_back(o + "_err");
    header.push_back(o + "_chi2_dof");
  }
  header.insert(header.end(), {"strain", "wall_s", "cpu_s"});
  for (const auto& h : resolved_headlines()) header.push_back(h + "_resolved_runs");
  std::string out = fmt::format("{}\n", fmt::join(header, ","));

  // State points in order of their first run.
  const auto runs = ws.runs();
  std::vector<std::vector<const RunRecord*>> points;
  std::map<std::vector<std::string>, std::size_t> index;
  for (const RunRecord* r : done_rows(ws, runs, campaign_name)) {
    std::vector<std::string> key;
    for (const auto& k : params) key.push_back(parameter_cell(*r, k));
    const auto [it, added] = index.try_emplace(key, points.size());
    if (added) points.emplace_back();
    points[it->second].push_back(r);
  }
  for (const auto& point : points) {
    const RunRecord& first = *point.front();
    std::vector<std::string> seeds;
    for (const RunRecord* r : point) seeds.push_back(parameter_cell(*r, "seed"));
    std::vector<std::string> cells = {field(campaign_name.empty() ? first.campaign : campaign_name),
                                      fmt::format("{}", point.size()), field(fmt::format("{}", fmt::join(seeds, ";")))};
    for (const auto& k : params) cells.push_back(parameter_cell(first, k));
    for (const auto& o : observables()) {
      Replicas rep;
      for (const RunRecord* r : point) {
        const auto& s = r->summary;
        if (!s.contains(o) || !s[o].is_object() || !s[o].contains("mean") || !s[o].contains("err")) continue;
        rep.mean.push_back(s[o]["mean"].get<double>());
        rep.err.push_back(s[o]["err"].get<double>());
      }
      if (rep.mean.empty()) {
        cells.insert(cells.end(), {"", "", ""});
        continue;
      }
      const Combined c = combine(rep);
      cells.push_back(cell(c.mean));
      cells.push_back(cell(c.err));
      cells.push_back(std::isnan(c.chi2_dof) ? "" : cell(c.chi2_dof));
    }
    double strain = 0, wall = 0, cpu = 0;
    bool all_cpu = true;
    for (const RunRecord* r : point) {
      const auto& s = r->summary;
      strain += s.value("strain", 0.0) / static_cast<double>(point.size());
      wall += s.value("wall_s", 0.0);
      all_cpu = all_cpu && s.contains("cpu_s");
      cpu += s.value("cpu_s", 0.0);
    }
    cells.push_back(cell(strain));
    cells.push_back(cell(wall));
    cells.push_back(all_cpu ? cell(cpu) : "");
    // How many of the point's runs vouch for their own bar (empty when none reports the flag):
    // where all do, the combined error is the bars' (README "Are the error bars right?").
    for (const auto& h : resolved_headlines()) {
      int reported = 0, resolved = 0;
      for (const RunRecord* r : point)
        if (const auto it = r->summary.find(h + "_err_resolved"); it != r->summary.end() && it->is_boolean())
          ++reported, resolved += it->get<bool>() ? 1 : 0;
      cells.push_back(reported ? fmt::format("{}", resolved) : "");
    }
    out += fmt::format("{}\n", fmt::join(cells, ","));
  }
  return out;
}

}  // namespace jamflow::campaign
