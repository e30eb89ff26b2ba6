// `jamflow status`: counts by state and one row per run, from the index (snapshot_workspace:
// while the index is fresh, no stat of a finished run) and at most one scheduler poll. The
// text form is built straight from the snapshot's views, without an intermediate JSON
// document or a string per cell: on 100 000 runs that document alone costs more than the 1 s
// budget.
#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/index_line.hpp"
#include "campaign/slurm_queue.hpp"
#include "campaign/workspace_index.hpp"

namespace jamflow::campaign {

namespace {

const std::vector<RunState> all_states = {RunState::planned, RunState::running, RunState::done,
                                          RunState::failed,  RunState::corrupt, RunState::stale};

struct Status {
  WorkspaceSnapshot snap;
  std::map<std::string, std::string> scheduler;  ///< run id -> "12_3 PENDING"
  std::vector<std::string> jobs;
  bool squeue_ok = false;
  std::size_t queued = 0;
  std::map<RunState, std::size_t> counts;
};

Status gather(const std::filesystem::path& ws) {
  Status s;
  s.snap = snapshot_workspace(ws);
  const auto submitted = read_submitted_jobs(ws);
  for (const auto& j : submitted) s.jobs.push_back(j.job_id);
  if (!s.jobs.empty()) {
    const auto states = squeue_states(s.jobs);
    s.squeue_ok = states.has_value();
    if (states) s.scheduler = run_scheduler_states(submitted, *states);
  }
  for (const auto& e : s.snap.runs) {
    ++s.counts[e.state];
    if (e.state == RunState::planned && !s.scheduler.empty())
      if (auto it = s.scheduler.find(std::string(e.id)); it != s.scheduler.end() && it->second.find("PENDING") != std::string::npos)
        ++s.queued;
  }
  return s;
}

std::string short_number(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "-";
  return v.dump();
}

struct Row {
  std::string_view id;
  std::string_view campaign;
  std::string_view state;
  const std::array<std::string, 6>& cells;  ///< N, phi, e, tau_c, dispersity, seed
  std::string_view note;
};

void append_header(std::string& out, const std::string& ws, std::size_t total,
                   const std::vector<std::pair<std::string, std::size_t>>& counts, const std::vector<std::string>& jobs,
                   std::size_t queued, bool squeue_ok) {
  out += fmt::format("workspace {}: {} runs\n", ws, total);
  std::string line;
  for (const auto& [name, n] : counts) line += fmt::format("  {} {}", name, n);
  out += line.substr(2) + "\n";
  if (!jobs.empty())
    out += fmt::format("slurm jobs {}: {} queued{}\n", fmt::join(jobs, ","), queued,
                       squeue_ok ? "" : " (squeue unavailable: scheduler states unknown)");
}

void append_row(std::string& out, const Row& r) {
  fmt::format_to(std::back_inserter(out), "{:<16}  {:<24}  {:<8}  {:>6}  {:>8}  {:>6}  {:>10}  {:>4}  {}\n", r.id,
                 r.campaign, r.state, r.cells[0], r.cells[1], r.cells[2], r.cells[3], r.cells[5], r.note);
}

const char* table_header = "\n{:<16}  {:<24}  {:<8}  {:>6}  {:>8}  {:>6}  {:>10}  {:>4}  {}\n";

std::string note_of(std::string_view state, std::string_view reason, bool checkpoint, const std::string* slurm) {
  std::string note(reason);
  if (state == "planned" && checkpoint) note = "resumes from checkpoint";
  if (slurm) note += (note.empty() ? "slurm " : "; slurm ") + *slurm;
  return note;
}

/// A JSON string literal: the text itself when nothing in it needs escaping (ids, campaign
/// names, most reasons), else nlohmann's serialisation of it.
void append_json_string(std::string& out, std::string_view text) {
  const bool plain = std::none_of(text.begin(), text.end(), [](char c) {
    return c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20;
  });
  if (plain) {
    out += '"';
    out += text;
    out += '"';
  } else {
    out += nlohmann::json(std::string(text)).dump();
  }
}

}  // namespace

nlohmann::json status_json(const std::filesystem::path& ws) {
  const Status s = gather(ws);
  nlohmann::json counts = nlohmann::json::object();
  for (auto st : all_states) counts[to_string(st)] = s.counts.count(st) ? s.counts.at(st) : 0;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& e : s.snap.runs) {
    nlohmann::json row = {{"id", e.id},         {"campaign", e.campaign},         {"state", to_string(e.state)},
                          {"reason", e.reason}, {"checkpoint", e.has_checkpoint}, {"params", label_object(e.label)}};
    if (auto it = s.scheduler.find(std::string(e.id)); it != s.scheduler.end()) row["slurm"] = it->second;
    runs.push_back(std::move(row));
  }
  nlohmann::json out = {{"workspace", ws.string()}, {"total", s.snap.runs.size()}, {"counts", counts}, {"runs", runs}};
  if (!s.jobs.empty()) out["slurm"] = {{"jobs", s.jobs}, {"squeue", s.squeue_ok ? "ok" : "unavailable"}, {"queued", s.queued}};
  return out;
}

std::string status_json_report(const std::filesystem::path& ws) {
  const Status s = gather(ws);
  std::string out;
  out.reserve(s.snap.runs.size() * 160 + 512);
  out += "{\"workspace\": ";
  append_json_string(out, ws.string());
  fmt::format_to(std::back_inserter(out), ", \"total\": {}, \"counts\": {{", s.snap.runs.size());
  for (std::size_t k = 0; k < all_states.size(); ++k)
    fmt::format_to(std::back_inserter(out), "{}\"{}\": {}", k ? ", " : "", to_string(all_states[k]),
                   s.counts.count(all_states[k]) ? s.counts.at(all_states[k]) : 0);
  out += "},\n\"runs\": [";
  std::array<std::string, 6> state_names;
  for (auto st : all_states) state_names[static_cast<std::size_t>(st)] = to_string(st);
  bool first = true;
  for (const auto& e : s.snap.runs) {
    out += first ? "\n{\"id\": " : ",\n{\"id\": ";
    first = false;
    append_json_string(out, e.id);
    out += ", \"campaign\": ";
    append_json_string(out, e.campaign);
    out += ", \"state\": \"";
    out += state_names[static_cast<std::size_t>(e.state)];
    out += "\", \"reason\": ";
    append_json_string(out, e.reason);
    out += e.has_checkpoint ? ", \"checkpoint\": true, \"params\": {" : ", \"checkpoint\": false, \"params\": {";
    bool first_key = true;
    // The label's elements are JSON tokens already (written by nlohmann): spliced, nulls left out.
    for_each_label_element(e.label, [&](std::size_t k, std::string_view token) {
      if (token == "null") return;
      out += first_key ? "\"" : ", \"";
      first_key = false;
      out += label_keys[k];
      out += "\": ";
      out += token;
    });
    out += '}';
    if (!s.scheduler.empty())
      if (auto it = s.scheduler.find(std::string(e.id)); it != s.scheduler.end()) {
        out += ", \"slurm\": ";
        append_json_string(out, it->second);
      }
    out += '}';
  }
  out += "\n]";
  if (!s.jobs.empty()) {
    out += ",\n\"slurm\": {\"jobs\": [";
    for (std::size_t k = 0; k < s.jobs.size(); ++k) {
      if (k) out += ", ";
      append_json_string(out, s.jobs[k]);
    }
    fmt::format_to(std::back_inserter(out), "], \"squeue\": \"{}\", \"queued\": {}}}", s.squeue_ok ? "ok" : "unavailable",
                   s.queued);
  }
  out += "}\n";
  return out;
}

std::string status_text(const nlohmann::json& st) {
  std::vector<std::pair<std::string, std::size_t>> counts;
  for (auto s : all_states) counts.emplace_back(to_string(s), st["counts"][to_string(s)].get<std::size_t>());
  std::vector<std::string> jobs;
  std::size_t queued = 0;
  bool ok = false;
  if (st.contains("slurm")) {
    jobs = st["slurm"]["jobs"].get<std::vector<std::string>>();
    queued = st["slurm"]["queued"].get<std::size_t>();
    ok = st["slurm"]["squeue"] == "ok";
  }
  std::string out;
  append_header(out, st["workspace"].get<std::string>(), st["total"].get<std::size_t>(), counts, jobs, queued, ok);
  if (st["runs"].empty()) return out;
  out += fmt::format(fmt::runtime(table_header), "id", "campaign", "state", "N", "phi", "e", "tau_c", "seed", "note");
  for (const auto& r : st["runs"]) {
    const std::string slurm = r.contains("slurm") ? r["slurm"].get<std::string>() : std::string();
    const std::string id = r["id"], campaign = r["campaign"], state = r["state"];
    std::array<std::string, 6> cells;
    for (std::size_t i = 0; i < cells.size(); ++i)
      cells[i] = r["params"].contains(label_keys[i]) ? short_number(r["params"][label_keys[i]]) : std::string("-");
    const std::string note = note_of(state, r["reason"].get<std::string>(), r["checkpoint"].get<bool>(),
                                     r.contains("slurm") ? &slurm : nullptr);
    append_row(out, {id, campaign, state, cells, note});
  }
  return out;
}

std::string status_report(const std::filesystem::path& ws) {
  const Status s = gather(ws);
  std::vector<std::pair<std::string, std::size_t>> counts;
  for (auto st : all_states) counts.emplace_back(to_string(st), s.counts.count(st) ? s.counts.at(st) : 0);
  std::string out;
  out.reserve(s.snap.runs.size() * 110 + 512);
  append_header(out, ws.string(), s.snap.runs.size(), counts, s.jobs, s.queued, s.squeue_ok);
  if (s.snap.runs.empty()) return out;
  out += fmt::format(fmt::runtime(table_header), "id", "campaign", "state", "N", "phi", "e", "tau_c", "seed", "note");
  std::array<std::string, 6> cells;  // reused: no allocation per row once they have grown
  std::array<std::string, 6> state_names;
  for (auto st : all_states) state_names[static_cast<std::size_t>(st)] = to_string(st);
  for (const auto& e : s.snap.runs) {
    const auto it = s.scheduler.empty() ? s.scheduler.end() : s.scheduler.find(std::string(e.id));
    const std::string& state = state_names[static_cast<std::size_t>(e.state)];
    label_cells(e.label, cells);
    const bool plain = e.reason.empty() && !(e.state == RunState::planned && e.has_checkpoint) && it == s.scheduler.end();
    const std::string note = plain ? std::string() : note_of(state, e.reason, e.has_checkpoint, it == s.scheduler.end() ? nullptr : &it->second);
    append_row(out, {e.id, e.campaign, state, cells, note});
  }
  return out;
}

}  // namespace jamflow::campaign
