#include "campaign/workspace_index.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "campaign/atomic_file.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/workspace_layout.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;

namespace {

RunState parse_state(const std::string& s) {
  for (auto st : {RunState::planned, RunState::running, RunState::done, RunState::failed, RunState::corrupt,
                  RunState::stale})
    if (to_string(st) == s) return st;
  return RunState::corrupt;
}

nlohmann::json to_json(const IndexEntry& e) {
  return {{"id", e.id},
          {"campaign", e.campaign},
          {"state", to_string(e.state)},
          {"reason", e.reason},
          {"engine", e.engine},
          {"checkpoint", e.has_checkpoint},
          {"stamp", {e.stamp.summary_mtime_ns, e.stamp.result_size, e.stamp.failure_mtime_ns, e.stamp.params_size}},
          {"label", e.label}};
}

std::optional<IndexEntry> from_json(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("id") || !j.contains("stamp") || !j["stamp"].is_array() || j["stamp"].size() != 4)
    return std::nullopt;
  try {
    IndexEntry e;
    e.id = j["id"].get<std::string>();
    e.campaign = j.value("campaign", std::string());
    e.state = parse_state(j.value("state", std::string()));
    e.reason = j.value("reason", std::string());
    e.engine = j.value("engine", std::string());
    e.has_checkpoint = j.value("checkpoint", false);
    e.stamp = {j["stamp"][0].get<std::int64_t>(), j["stamp"][1].get<std::int64_t>(), j["stamp"][2].get<std::int64_t>(),
               j["stamp"][3].get<std::int64_t>()};
    e.label = j.value("label", nlohmann::json::object());
    return e;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::map<std::string, IndexEntry> read_index(const fs::path& ws) {
  std::map<std::string, IndexEntry> out;
  auto text = read_file(layout::index_file(ws));
  if (!text) return out;
  std::istringstream in(*text);
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (auto e = from_json(j)) out.emplace(e->id, std::move(*e));
  }
  return out;
}

nlohmann::json label_of(const nlohmann::json& params) {
  nlohmann::json label = nlohmann::json::object();
  if (!params.is_object()) return label;
  for (const char* k : {"N", "phi", "e", "tau_c", "dispersity", "seed"})
    if (params.contains(k)) label[k] = params[k];
  return label;
}

bool is_final(RunState s) { return s == RunState::done || s == RunState::stale || s == RunState::failed; }

}  // namespace

std::vector<CampaignEntry> read_campaign_entries(const fs::path& ws) {
  std::vector<CampaignEntry> out;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(layout::campaigns_dir(ws), ec)) {
    if (f.path().extension() != ".json" || f.path().filename().string().front() == '.') continue;
    auto text = read_file(f.path());
    if (!text) continue;
    auto j = nlohmann::json::parse(*text, nullptr, false);
    if (!j.is_object() || !j.contains("runs") || !j["runs"].is_array()) continue;
    CampaignEntry c;
    c.name = j.value("name", f.path().stem().string());
    c.registered = j.value("registered", 0.0);
    for (const auto& id : j["runs"])
      if (id.is_string()) c.runs.push_back(id.get<std::string>());
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.registered != b.registered ? a.registered < b.registered : a.name < b.name;
  });
  return out;
}

std::vector<IndexEntry> scan_workspace(const fs::path& ws, bool write_index) {
  const std::string engine = sim::engine_version();
  auto cached = read_index(ws);
  bool changed = false;

  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(layout::runs_dir(ws), ec))
    if (d.is_directory(ec)) ids.push_back(d.path().filename().string());

  // Order: campaigns by registration, runs in their campaign's order, then runs of none.
  const auto campaigns = read_campaign_entries(ws);
  std::map<std::string, std::string> first_campaign;
  std::vector<std::string> ordered;
  std::set<std::string> present(ids.begin(), ids.end());
  for (const auto& c : campaigns)
    for (const auto& id : c.runs)
      if (present.count(id) && first_campaign.emplace(id, c.name).second) ordered.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (const auto& id : ids)
    if (!first_campaign.count(id)) ordered.push_back(id);

  std::vector<IndexEntry> out;
  out.reserve(ordered.size());
  for (const auto& id : ordered) {
    const fs::path dir = layout::run_dir(ws, id);
    const FileStamp stamp = stamp_of(dir);
    const auto hit = cached.find(id);
    IndexEntry e;
    if (hit != cached.end() && hit->second.stamp == stamp && hit->second.state != RunState::corrupt) {
      e = hit->second;
      if (e.state == RunState::done || e.state == RunState::stale) {
        // Same files as when inspected: only the engine may have changed since.
        const RunState now = e.engine == engine ? RunState::done : RunState::stale;
        if (now != e.state) {
          e = IndexEntry{};  // re-inspect: the staleness reason needs the files anyway
        }
      } else if (!is_final(e.state)) {
        e.state = is_locked(dir / layout::lock) ? RunState::running : RunState::planned;
        e.has_checkpoint = fs::exists(dir / layout::checkpoint) || fs::exists(dir / layout::checkpoint_prev);
      }
    }
    if (e.id.empty()) {
      const RunInspection r = inspect_run(dir, engine);
      e.id = id;
      e.state = r.state;
      e.reason = r.reason;
      e.engine = r.engine;
      e.has_checkpoint = r.has_checkpoint;
      e.stamp = r.stamp;
      e.label = label_of(r.params);
    }
    const auto fc = first_campaign.find(id);
    e.campaign = fc == first_campaign.end() ? std::string() : fc->second;
    if (hit == cached.end() || to_json(hit->second) != to_json(e)) changed = true;
    out.push_back(std::move(e));
  }
  if (cached.size() != out.size()) changed = true;

  if (write_index && changed && fs::is_directory(layout::runs_dir(ws))) {
    try {
      // One writer at a time; a second one skips: the cache is refreshed by the next call.
      if (auto lock = RunLock::try_acquire(layout::index_lock(ws))) {
        std::string text;
        text.reserve(out.size() * 256);
        for (const auto& e : out) text += to_json(e).dump() + '\n';
        write_file_atomic(layout::index_file(ws), text);
      }
    } catch (const std::exception&) {
      // A read-only workspace still has a status; only the cache is not refreshed.
    }
  }
  return out;
}

}  // namespace jamflow::campaign
