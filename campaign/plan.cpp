// `jamflow plan`: the dry run. Reads the workspace (never writes it) and estimates the cost of
// the runs still to compute from their parameters alone.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/executors.hpp"
#include "campaign/plan_speed.hpp"
#include "campaign/workspace_index.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace {

struct RunCost {
  double lo, hi;        ///< sheared steps: (strain_equil + strain) / (γ̇ Δt), preparation not counted
  double phi, N, threads;
};

RunCost run_cost(const nlohmann::json& params) {
  const sim::Parameters p = sim::parameters_from_json(params);
  const sim::Derived d = sim::derive(p);
  const double per_strain = 1.0 / (d.gamma_dot * p.dt);
  const double lo = (p.strain_equil + p.strain_sample) * per_strain;
  const double hi = p.target_rel_error > 0 ? (p.strain_equil + std::max(p.strain_max, p.strain_sample)) * per_strain : lo;
  return {std::ceil(lo), std::ceil(hi), p.phi, static_cast<double>(p.N), static_cast<double>(std::max(1, p.threads))};
}

}  // namespace

nlohmann::json plan_json(const std::vector<Campaign>& campaigns, const std::filesystem::path& ws) {
  std::map<std::string, IndexEntry> state;
  // Per-run speed (plan_speed.hpp): rates differ ~3x between phi = 0.80 and 0.84 (contacts) and
  // fall with N, so one speed for all runs misestimates a mixed campaign.
  SpeedModel model;
  if (std::filesystem::exists(ws)) {
    for (auto& e : scan_workspace(ws, false)) state.emplace(e.id, std::move(e));
    for (const auto& r : WorkspaceReader(ws).runs())
      if (r.state == RunState::done && r.summary.is_object()) {
        const RunCost c = run_cost(r.params);
        if (const double rate = measured_rate(r.summary, static_cast<int>(c.threads)); rate > 0)
          model.samples.push_back({c.phi, c.N, rate});
      }
  }
  nlohmann::json out = {{"workspace", ws.string()}, {"campaigns", nlohmann::json::array()}};
  double total_lo = 0, total_hi = 0, core_s_lo = 0, core_s_hi = 0;
  std::size_t to_create = 0, to_compute = 0;
  std::set<std::string> seen;
  for (const auto& c : campaigns) {
    nlohmann::json cj = {{"name", c.name}, {"file", c.file.string()}, {"runs", c.runs.size()}};
    nlohmann::json create = nlohmann::json::array(), present = nlohmann::json::object();
    double lo = 0, hi = 0, core_lo = 0, core_hi = 0;
    std::size_t compute = 0;
    const std::set<std::string> keys = naming_keys(c);
    for (const auto& r : c.runs) {
      const auto it = state.find(r.id);
      if (it == state.end()) {
        const nlohmann::json label = run_label(keys, r.params);
        create.push_back({{"id", r.id}, {"params", describe(label)}});
      } else {
        const std::string s = to_string(it->second.state);
        present[s] = present.value(s, 0) + 1;
        if (it->second.state != RunState::planned && it->second.state != RunState::running) continue;
      }
      ++compute;
      const RunCost rc = run_cost(r.params);
      const double a = rc.lo, b = rc.hi, n = rc.N, threads = rc.threads, speed = model.speed(rc.phi, rc.N);
      if (seen.insert(r.id).second) {
        total_lo += n * a, total_hi += n * b;
        core_s_lo += n * a / speed * threads, core_s_hi += n * b / speed * threads;
        ++to_compute;
        if (it == state.end()) ++to_create;
      }
      lo += n * a, hi += n * b;
      core_lo += n * a / speed * threads, core_hi += n * b / speed * threads;
    }
    cj["to_create"] = create;
    cj["present"] = present;
    cj["to_compute"] = compute;
    cj["particle_steps"] = {lo, hi};
    cj["core_hours"] = {core_lo / 3600, core_hi / 3600};
    out["campaigns"].push_back(std::move(cj));
  }
  out["total"] = {{"to_create", to_create},
                  {"to_compute", to_compute},
                  {"particle_steps", {total_lo, total_hi}},
                  {"core_hours", {core_s_lo / 3600, core_s_hi / 3600}},
                  // The effective rate: particle-steps over core-seconds of the runs to compute.
                  {"particle_steps_per_s", core_s_lo > 0 ? total_lo / core_s_lo : model.speed(0.8, 2401)},
                  {"speed_source", model.source()}};
  return out;
}

std::string plan_text(const nlohmann::json& plan) {
  auto range = [](const nlohmann::json& r, const char* fmtspec) {
    const double a = r[0].get<double>(), b = r[1].get<double>();
    return a == b ? fmt::format(fmt::runtime(fmtspec), a)
                  : fmt::format(fmt::runtime(fmtspec), a) + " to " + fmt::format(fmt::runtime(fmtspec), b);
  };
  std::string out;
  for (const auto& c : plan["campaigns"]) {
    std::string present;
    for (const auto& [k, v] : c["present"].items()) present += fmt::format("{}{} {}", present.empty() ? "" : ", ", v.get<int>(), k);
    out += fmt::format("campaign {} ({}): {} runs, {} to create, {} present{}\n", c["name"].get<std::string>(),
                       c["file"].get<std::string>(), c["runs"].get<std::size_t>(), c["to_create"].size(),
                       c["runs"].get<std::size_t>() - c["to_create"].size(), present.empty() ? "" : " (" + present + ")");
    for (const auto& r : c["to_create"])
      out += fmt::format("  + {}  {}\n", r["id"].get<std::string>(), r["params"].get<std::string>());
  }
  const auto& t = plan["total"];
  out += fmt::format(
      "total: {} run(s) to compute ({} new): {} particle-steps, {} core-hours at {:.3g} particle-steps/s per core on average ({})\n"
      "(particle-steps = N x (strain_equil + strain_sample, up to strain_max when target_rel_error > 0) / (gamma_dot dt);"
      " the preparation before shear is not counted)\n",
      t["to_compute"].get<std::size_t>(), t["to_create"].get<std::size_t>(), range(t["particle_steps"], "{:.3g}"),
      range(t["core_hours"], "{:.3g}"), t["particle_steps_per_s"].get<double>(), t["speed_source"].get<std::string>());
  return out;
}

}  // namespace jamflow::campaign
