// `jamflow plan`: the dry run. Reads the workspace (never writes it) and estimates the cost of
// the runs still to compute from their parameters alone.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/executors.hpp"
#include "campaign/workspace_index.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace {

// Used when the workspace has no done run to measure the engine speed from; the output says
// it is assumed. Measured on one core of the CI machine class (README, "Speed", "Scales"):
// whole quick-scale runs (N = 128-512, preparation included) 1.0e8 particle-steps per CPU
// second; sheared steps 1.5e8 at phi = 0.80 but 4.4e7 at phi = 0.84 (contacts), so 8e7.
constexpr double assumed_speed = 8e7;

/// Sheared steps of a run: (strain_equil + strain) / (γ̇ Δt); the preparation is not counted.
std::pair<double, double> sheared_steps(const nlohmann::json& params) {
  const sim::Parameters p = sim::parameters_from_json(params);
  const sim::Derived d = sim::derive(p);
  const double per_strain = 1.0 / (d.gamma_dot * p.dt);
  const double lo = (p.strain_equil + p.strain_sample) * per_strain;
  const double hi = p.target_rel_error > 0 ? (p.strain_equil + std::max(p.strain_max, p.strain_sample)) * per_strain : lo;
  return {std::ceil(lo), std::ceil(hi)};
}

}  // namespace

nlohmann::json plan_json(const std::vector<Campaign>& campaigns, const std::filesystem::path& ws) {
  std::map<std::string, IndexEntry> state;
  std::vector<double> speeds;
  if (std::filesystem::exists(ws)) {
    for (auto& e : scan_workspace(ws, false)) state.emplace(e.id, std::move(e));
    for (const auto& r : WorkspaceReader(ws).runs())
      if (r.state == RunState::done && r.summary.is_object() && r.summary.contains("particle_steps_per_s") &&
          r.summary["particle_steps_per_s"].is_number())
        speeds.push_back(r.summary["particle_steps_per_s"].get<double>() /
                         std::max(1, r.params.value("threads", 1)));
  }
  double speed = assumed_speed;
  std::string speed_source = "assumed (no done run in the workspace to measure it from)";
  if (!speeds.empty()) {
    std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
    speed = speeds[speeds.size() / 2];
    speed_source = fmt::format("measured: median over {} done run(s) in the workspace", speeds.size());
  }
  nlohmann::json out = {{"workspace", ws.string()}, {"campaigns", nlohmann::json::array()}};
  double total_lo = 0, total_hi = 0, core_s_lo = 0, core_s_hi = 0;
  std::size_t to_create = 0, to_compute = 0;
  std::set<std::string> seen;
  for (const auto& c : campaigns) {
    nlohmann::json cj = {{"name", c.name}, {"file", c.file.string()}, {"runs", c.runs.size()}};
    nlohmann::json create = nlohmann::json::array(), present = nlohmann::json::object();
    double lo = 0, hi = 0;
    std::size_t compute = 0;
    for (const auto& r : c.runs) {
      const auto it = state.find(r.id);
      if (it == state.end()) {
        nlohmann::json label = nlohmann::json::object();
        for (const char* k : {"N", "phi", "e", "tau_c", "seed"})
          if (r.params.contains(k)) label[k] = r.params[k];
        create.push_back({{"id", r.id}, {"params", describe(label)}});
      } else {
        const std::string s = to_string(it->second.state);
        present[s] = present.value(s, 0) + 1;
        if (it->second.state != RunState::planned && it->second.state != RunState::running) continue;
      }
      ++compute;
      const auto [a, b] = sheared_steps(r.params);
      const double n = r.params.value("N", 0);
      if (seen.insert(r.id).second) {
        const double threads = std::max(1, r.params.value("threads", 1));
        total_lo += n * a, total_hi += n * b;
        core_s_lo += n * a / speed * threads, core_s_hi += n * b / speed * threads;
        ++to_compute;
        if (it == state.end()) ++to_create;
      }
      lo += n * a, hi += n * b;
    }
    cj["to_create"] = create;
    cj["present"] = present;
    cj["to_compute"] = compute;
    cj["particle_steps"] = {lo, hi};
    out["campaigns"].push_back(std::move(cj));
  }
  out["total"] = {{"to_create", to_create},
                  {"to_compute", to_compute},
                  {"particle_steps", {total_lo, total_hi}},
                  {"core_hours", {core_s_lo / 3600, core_s_hi / 3600}},
                  {"particle_steps_per_s", speed},
                  {"speed_source", speed_source}};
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
      "total: {} run(s) to compute ({} new): {} particle-steps, {} core-hours at {:.3g} particle-steps/s per core ({})\n"
      "(particle-steps = N x (strain_equil + strain_sample, up to strain_max when target_rel_error > 0) / (gamma_dot dt);"
      " the preparation before shear is not counted)\n",
      t["to_compute"].get<std::size_t>(), t["to_create"].get<std::size_t>(), range(t["particle_steps"], "{:.3g}"),
      range(t["core_hours"], "{:.3g}"), t["particle_steps_per_s"].get<double>(), t["speed_source"].get<std::string>());
  return out;
}

}  // namespace jamflow::campaign
