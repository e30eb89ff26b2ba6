// `jamflow status`: counts by state and one row per run, from the index (refreshed by a scan
// of the run directories' stamps) and at most one scheduler poll.
#include <map>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/slurm_queue.hpp"
#include "campaign/workspace_index.hpp"

namespace jamflow::campaign {

namespace {
const std::vector<RunState> all_states = {RunState::planned, RunState::running, RunState::done,
                                          RunState::failed,  RunState::corrupt, RunState::stale};

std::string short_number(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "-";
  return v.dump();
}
}  // namespace

nlohmann::json status_json(const std::filesystem::path& ws) {
  const auto entries = scan_workspace(ws, true);
  nlohmann::json counts = nlohmann::json::object();
  for (auto s : all_states) counts[to_string(s)] = 0;

  const auto jobs = read_submitted_jobs(ws);
  std::map<std::string, std::string> scheduler;
  nlohmann::json slurm = nullptr;
  if (!jobs.empty()) {
    std::vector<std::string> ids;
    for (const auto& j : jobs) ids.push_back(j.job_id);
    const auto states = squeue_states(ids);
    slurm = {{"jobs", ids}, {"squeue", states ? "ok" : "unavailable"}};
    if (states) scheduler = run_scheduler_states(jobs, *states);
  }
  std::size_t queued = 0;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& e : entries) {
    counts[to_string(e.state)] = counts[to_string(e.state)].get<int>() + 1;
    nlohmann::json row = {{"id", e.id},           {"campaign", e.campaign},     {"state", to_string(e.state)},
                          {"reason", e.reason},   {"checkpoint", e.has_checkpoint}, {"params", e.label}};
    if (auto it = scheduler.find(e.id); it != scheduler.end()) {
      row["slurm"] = it->second;
      if (e.state == RunState::planned && it->second.find("PENDING") != std::string::npos) ++queued;
    }
    runs.push_back(std::move(row));
  }
  nlohmann::json out = {{"workspace", ws.string()}, {"total", entries.size()}, {"counts", counts}, {"runs", runs}};
  if (!slurm.is_null()) {
    slurm["queued"] = queued;
    out["slurm"] = slurm;
  }
  return out;
}

std::string status_text(const nlohmann::json& st) {
  std::string out = fmt::format("workspace {}: {} runs\n", st["workspace"].get<std::string>(), st["total"].get<std::size_t>());
  std::string line;
  for (auto s : all_states) line += fmt::format("  {} {}", to_string(s), st["counts"][to_string(s)].get<int>());
  out += line.substr(2) + "\n";
  if (st.contains("slurm")) {
    const auto& s = st["slurm"];
    out += fmt::format("slurm jobs {}: {} queued{}\n", fmt::join(s["jobs"].get<std::vector<std::string>>(), ","),
                       s["queued"].get<std::size_t>(),
                       s["squeue"] == "ok" ? "" : " (squeue unavailable: scheduler states unknown)");
  }
  if (st["runs"].empty()) return out;
  out += fmt::format("\n{:<16}  {:<24}  {:<8}  {:>6}  {:>8}  {:>6}  {:>10}  {:>4}  {}\n", "id", "campaign", "state", "N",
                     "phi", "e", "tau_c", "seed", "note");
  for (const auto& r : st["runs"]) {
    const auto& p = r["params"];
    auto get = [&](const char* k) { return p.contains(k) ? short_number(p[k]) : std::string("-"); };
    std::string note = r["reason"].get<std::string>();
    if (r["state"] == "planned" && r["checkpoint"].get<bool>()) note = "resumes from checkpoint";
    if (r.contains("slurm")) note += (note.empty() ? "" : "; ") + std::string("slurm ") + r["slurm"].get<std::string>();
    out += fmt::format("{:<16}  {:<24}  {:<8}  {:>6}  {:>8}  {:>6}  {:>10}  {:>4}  {}\n", r["id"].get<std::string>(),
                       r["campaign"].get<std::string>(), r["state"].get<std::string>(), get("N"), get("phi"), get("e"),
                       get("tau_c"), get("seed"), note);
  }
  return out;
}

}  // namespace jamflow::campaign
