#include "campaign/workspace_index.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "campaign/atomic_file.hpp"
#include "campaign/index_line.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/workspace_layout.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;

namespace {

bool same_entry(const IndexEntry& a, const IndexEntry& b) {
  return a.id == b.id && a.campaign == b.campaign && a.state == b.state && a.reason == b.reason &&
         a.engine == b.engine && a.has_checkpoint == b.has_checkpoint && a.stamp == b.stamp && a.label == b.label;
}

std::unordered_map<std::string, IndexEntry> read_index(const fs::path& ws) {
  std::unordered_map<std::string, IndexEntry> out;
  auto text = read_file(layout::index_file(ws));
  if (!text) return out;
  std::size_t pos = 0;
  while (pos < text->size()) {
    std::size_t nl = text->find('\n', pos);
    if (nl == std::string::npos) nl = text->size();
    if (auto e = parse_index_line(std::string_view(*text).substr(pos, nl - pos))) {
      std::string id = e->id;
      out.emplace(std::move(id), std::move(*e));
    }
    pos = nl + 1;
  }
  return out;
}

std::string label_of(const nlohmann::json& params) {
  nlohmann::json label = nlohmann::json::array();
  for (const char* k : label_keys)
    label.push_back(params.is_object() && params.contains(k) ? params[k] : nlohmann::json());
  return label.dump();
}

/// Names in WORKSPACE/runs (readdir: no stat per entry).
std::vector<std::string> list_runs(const fs::path& ws) {
  std::vector<std::string> ids;
  DIR* d = ::opendir(layout::runs_dir(ws).c_str());
  if (!d) return ids;
  while (const dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    if (e->d_type != DT_DIR && e->d_type != DT_UNKNOWN) continue;
    ids.emplace_back(e->d_name);
  }
  ::closedir(d);
  return ids;
}

bool is_final(RunState s) { return s == RunState::done || s == RunState::stale || s == RunState::failed; }

}  // namespace

nlohmann::json label_object(const IndexEntry& e) {
  nlohmann::json out = nlohmann::json::object();
  const auto a = nlohmann::json::parse(e.label, nullptr, false);
  if (!a.is_array()) return out;
  for (std::size_t i = 0; i < a.size() && i < label_keys.size(); ++i)
    if (!a[i].is_null()) out[label_keys[i]] = a[i];
  return out;
}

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

std::vector<IndexEntry> scan_workspace(const fs::path& ws, bool write_index, bool quick) {
  const std::string engine = sim::engine_version();
  auto cached = read_index(ws);
  bool changed = false;
  std::vector<std::string> ids = list_runs(ws);

  // Order: campaigns by registration, runs in their campaign's order, then runs of none.
  const auto campaigns = read_campaign_entries(ws);
  std::unordered_map<std::string, const std::string*> first_campaign;
  first_campaign.reserve(ids.size());
  std::unordered_set<std::string> present(ids.begin(), ids.end());
  std::vector<std::string> ordered;
  ordered.reserve(ids.size());
  for (const auto& c : campaigns)
    for (const auto& id : c.runs)
      if (present.count(id) && first_campaign.emplace(id, &c.name).second) ordered.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (auto& id : ids)
    if (!first_campaign.count(id)) ordered.push_back(std::move(id));

  const int runs_fd = ::open(layout::runs_dir(ws).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  std::vector<IndexEntry> out;
  out.reserve(ordered.size());
  for (const auto& id : ordered) {
    const auto hit = cached.find(id);
    const bool trust_result = quick && hit != cached.end() && hit->second.state == RunState::done;
    FileStamp stamp = runs_fd >= 0 ? stamp_at(runs_fd, id, !trust_result) : stamp_of(layout::run_dir(ws, id));
    if (trust_result && stamp.summary_mtime_ns >= 0) stamp.result_size = hit->second.stamp.result_size;
    IndexEntry e;
    bool from_cache = false;
    if (hit != cached.end() && hit->second.stamp == stamp && hit->second.state != RunState::corrupt) {
      e = std::move(hit->second);
      from_cache = true;
      const RunState before = e.state;
      const bool checkpoint_before = e.has_checkpoint;
      if (e.state == RunState::done || e.state == RunState::stale) {
        // Same files as when inspected: only the engine may have changed since; the reason of
        // a new staleness needs the files, so re-inspect then.
        if ((e.engine == engine) != (e.state == RunState::done)) e = IndexEntry{}, from_cache = false;
      } else if (!is_final(e.state)) {
        const fs::path dir = layout::run_dir(ws, id);
        e.state = is_locked(dir / layout::lock) ? RunState::running : RunState::planned;
        e.has_checkpoint = fs::exists(dir / layout::checkpoint) || fs::exists(dir / layout::checkpoint_prev);
      }
      if (from_cache && (e.state != before || e.has_checkpoint != checkpoint_before)) changed = true;
    }
    if (e.id.empty()) {
      const RunInspection r = inspect_run(layout::run_dir(ws, id), engine);
      e.id = id;
      e.state = r.state;
      e.reason = r.reason;
      e.engine = r.engine;
      e.has_checkpoint = r.has_checkpoint;
      e.stamp = r.stamp;
      e.label = label_of(r.params);
    }
    const auto fc = first_campaign.find(id);
    const std::string& campaign = fc == first_campaign.end() ? std::string() : *fc->second;
    if (e.campaign != campaign) {
      e.campaign = campaign;
      changed = true;
    }
    if (!from_cache && (hit == cached.end() || !same_entry(hit->second, e))) changed = true;
    out.push_back(std::move(e));
  }
  if (runs_fd >= 0) ::close(runs_fd);
  if (cached.size() != out.size()) changed = true;

  if (write_index && changed && fs::is_directory(layout::runs_dir(ws))) {
    try {
      // One writer at a time; a second one skips: the cache is refreshed by the next call.
      if (auto lock = RunLock::try_acquire(layout::index_lock(ws))) {
        std::string text;
        text.reserve(out.size() * 200);
        for (const auto& e : out) {
          text += index_line(e);
          text += '\n';
        }
        write_file_atomic(layout::index_file(ws), text);
      }
    } catch (const std::exception&) {
      // A read-only workspace still has a status; only the cache is not refreshed.
    }
  }
  return out;
}

}  // namespace jamflow::campaign
