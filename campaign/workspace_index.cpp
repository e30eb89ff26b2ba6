#include "campaign/workspace_index.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "campaign/atomic_file.hpp"
#include "campaign/index_changes.hpp"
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

bool is_final(RunState s) { return s == RunState::done || s == RunState::stale || s == RunState::failed; }

/// Whether the index must be rewritten for `now` where it says `cached`. Whether a run not
/// final is running, and whether it has a checkpoint, is probed on every call anyway: a
/// change of only that is no reason to rewrite 100 000 lines.
bool worth_writing(const IndexEntry& cached, const IndexEntry& now) {
  if (is_final(cached.state) || is_final(now.state) || cached.state == RunState::corrupt ||
      now.state == RunState::corrupt)
    return !same_entry(cached, now);
  IndexEntry a = cached;
  a.state = now.state;
  a.has_checkpoint = now.has_checkpoint;
  return !same_entry(a, now);
}

/// index.jsonl mapped read-only (MAP_POPULATE: one fault-in instead of one per page).
class MappedIndex {
 public:
  explicit MappedIndex(const fs::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) data_ = static_cast<const char*>(p), size_ = static_cast<std::size_t>(st.st_size);
    }
    ::close(fd);
  }
  ~MappedIndex() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedIndex(const MappedIndex&) = delete;
  MappedIndex& operator=(const MappedIndex&) = delete;
  std::string_view text() const { return {data_ ? data_ : "", size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// The index split into its header and entry lines (views into the mapping).
struct IndexText {
  explicit IndexText(const fs::path& ws) : file(layout::index_file(ws)) {
    const std::string_view t = file.text();
    lines.reserve(static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n')));
    for (std::size_t pos = 0; pos < t.size();) {
      std::size_t nl = t.find('\n', pos);
      if (nl == std::string_view::npos) nl = t.size();
      const std::string_view line = t.substr(pos, nl - pos);
      if (pos == 0 && line.starts_with('{')) header = parse_index_header(line);
      else if (!line.empty()) lines.push_back(line);
      pos = nl + 1;
    }
  }
  MappedIndex file;
  std::optional<IndexHeader> header;
  std::vector<std::string_view> lines;
};

std::int64_t mtime_ns_of(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return -1;
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
}

/// The header the index would get now: taken before the runs are listed, so a change during
/// the scan makes the next call scan again.
IndexHeader current_header(const fs::path& ws, const std::string& engine) {
  return {engine, mtime_ns_of(layout::runs_dir(ws)), mtime_ns_of(layout::campaigns_dir(ws))};
}

/// The index lock, held from before the change markers are listed until the index is written
/// (index_changes.hpp); nullopt when another process holds it (that call does not write) or
/// the workspace is not writable.
std::optional<RunLock> index_lock(const fs::path& ws) {
  if (!fs::is_directory(layout::runs_dir(ws))) return std::nullopt;  // no workspace: nothing to cache
  try {
    return RunLock::try_acquire(layout::index_lock(ws));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void write_index(const fs::path& ws, const std::string& text) {
  try {
    write_file_atomic(layout::index_file(ws), text);
  } catch (const std::exception&) {
    // A read-only workspace still has a status; only the cache is not refreshed.
  }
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

/// The current state of one run, from `cached` while its files carry the same stamps.
/// `quick`: a run cached as done is trusted on its summary.json alone (no stat of result.h5).
/// `cached_changed`: set when the result differs from `cached` in what the index keeps.
IndexEntry check_run(const fs::path& ws, int runs_fd, const std::string& id, const std::string& engine,
                     const IndexEntry* cached, bool quick, bool& cached_changed) {
  const bool trust_result = quick && cached && cached->state == RunState::done;
  FileStamp stamp = runs_fd >= 0 ? stamp_at(runs_fd, id, !trust_result) : stamp_of(layout::run_dir(ws, id));
  if (trust_result && stamp.summary_mtime_ns >= 0) stamp.result_size = cached->stamp.result_size;
  if (cached && cached->stamp == stamp && cached->state != RunState::corrupt) {
    IndexEntry e = *cached;
    // Same files as when inspected: only the engine may have changed since; the reason of a
    // new staleness needs the files, so re-inspect then.
    const bool engine_flip =
        (e.state == RunState::done || e.state == RunState::stale) && (e.engine == engine) != (e.state == RunState::done);
    if (!engine_flip) {
      if (!is_final(e.state)) {
        const fs::path dir = layout::run_dir(ws, id);
        e.state = is_locked(dir / layout::lock) ? RunState::running : RunState::planned;
        e.has_checkpoint = fs::exists(dir / layout::checkpoint) || fs::exists(dir / layout::checkpoint_prev);
      }
      cached_changed = cached_changed || worth_writing(*cached, e);
      return e;
    }
  }
  const RunInspection r = inspect_run(layout::run_dir(ws, id), engine);
  IndexEntry e;
  e.id = id;
  e.campaign = cached ? cached->campaign : std::string();
  e.state = r.state;
  e.reason = r.reason;
  e.engine = r.engine;
  e.has_checkpoint = r.has_checkpoint;
  e.stamp = r.stamp;
  e.label = label_of(r.params);
  cached_changed = cached_changed || !cached || worth_writing(*cached, e);
  return e;
}

/// Runs of the workspace in index order: campaigns by registration, runs in their campaign's
/// order, then runs of none; with the first campaign that lists each.
std::vector<std::pair<std::string, std::string>> ordered_runs(const fs::path& ws) {
  std::vector<std::string> ids = list_runs(ws);
  const auto campaigns = read_campaign_entries(ws);
  std::unordered_set<std::string> present(ids.begin(), ids.end()), placed;
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(ids.size());
  for (const auto& c : campaigns)
    for (const auto& id : c.runs)
      if (present.count(id) && placed.insert(id).second) out.emplace_back(id, c.name);
  std::sort(ids.begin(), ids.end());
  for (auto& id : ids)
    if (!placed.count(id)) out.emplace_back(std::move(id), std::string());
  return out;
}

}  // namespace

nlohmann::json label_object(std::string_view label) {
  nlohmann::json out = nlohmann::json::object();
  const auto a = nlohmann::json::parse(label, nullptr, false);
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

std::vector<IndexEntry> scan_workspace(const fs::path& ws, bool write, bool quick) {
  const std::string engine = sim::engine_version();
  std::optional<RunLock> lock = write ? index_lock(ws) : std::nullopt;
  const IndexHeader header = current_header(ws, engine);
  const PendingChanges changes = lock ? pending_changes(ws) : PendingChanges{};
  std::unordered_map<std::string, IndexEntry> cached;
  bool changed = false;
  {
    const IndexText index(ws);
    changed = !index.header || *index.header != header;
    cached.reserve(index.lines.size());
    for (const auto line : index.lines)
      if (auto e = parse_index_line(line)) {
        std::string id = e->id;
        cached.emplace(std::move(id), std::move(*e));
      }
  }

  const auto ordered = ordered_runs(ws);
  const int runs_fd = ::open(layout::runs_dir(ws).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  std::vector<IndexEntry> out;
  out.reserve(ordered.size());
  for (const auto& [id, campaign] : ordered) {
    const auto hit = cached.find(id);
    IndexEntry e = check_run(ws, runs_fd, id, engine, hit == cached.end() ? nullptr : &hit->second, quick, changed);
    if (e.campaign != campaign) e.campaign = campaign, changed = true;
    out.push_back(std::move(e));
  }
  if (runs_fd >= 0) ::close(runs_fd);
  if (cached.size() != out.size()) changed = true;

  if (lock) {
    if (changed) {
      std::string text = index_header_line(header) + "\n";
      text.reserve(out.size() * 140 + text.size());
      for (const auto& e : out) {
        text += index_line(e);
        text += '\n';
      }
      write_index(ws, text);
    }
    clear_changes(ws, changes.markers);
  }
  return out;
}

WorkspaceSnapshot snapshot_workspace(const fs::path& ws) {
  struct Storage {
    explicit Storage(const fs::path& ws) : index(ws) {}
    IndexText index;
    std::deque<IndexEntry> entries;  // a deque: views into its strings stay valid as it grows
  };
  const std::string engine = sim::engine_version();
  std::optional<RunLock> lock = index_lock(ws);
  const IndexHeader header = current_header(ws, engine);
  const PendingChanges changes = pending_changes(ws);
  auto storage = std::make_shared<Storage>(ws);
  WorkspaceSnapshot snap;
  auto view_of = [](const IndexEntry& e) { return RunView{e.id, e.campaign, e.reason, e.label, e.state, e.has_checkpoint}; };
  auto full_scan = [&] {
    lock.reset();  // scan_workspace takes it itself
    storage->entries.clear();
    for (auto& e : scan_workspace(ws, true, /*quick=*/true)) storage->entries.push_back(std::move(e));
    snap.runs.clear();
    for (const auto& e : storage->entries) snap.runs.push_back(view_of(e));
    snap.from_index = false;
    snap.runs_checked = storage->entries.size();
    snap.storage = storage;
    return std::move(snap);
  };
  if (!storage->index.header || *storage->index.header != header || changes.workspace) return full_scan();

  // Fresh: trust every final line; check the runs not final, the corrupt ones, the marked ones.
  const int runs_fd = ::open(layout::runs_dir(ws).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const auto& lines = storage->index.lines;
  std::vector<const IndexEntry*> rewritten(lines.size(), nullptr);
  bool changed = false, bad_line = false;
  snap.runs.reserve(lines.size());
  for (std::size_t i = 0; i < lines.size() && !bad_line; ++i) {
    const auto v = parse_index_view(lines[i]);
    if (!v) {
      bad_line = true;
      break;
    }
    const bool marked = !changes.runs.empty() && changes.runs.count(std::string(v->id));
    if (!marked && is_final(v->state) && !v->escaped) {
      snap.runs.push_back({v->id, v->campaign, v->reason, v->label, v->state, v->has_checkpoint});
      continue;
    }
    auto cached = parse_index_line(lines[i]);
    if (!cached) {
      bad_line = true;
      break;
    }
    if (marked || !is_final(v->state)) {
      storage->entries.push_back(check_run(ws, runs_fd, cached->id, engine, &*cached, !marked, changed));
      ++snap.runs_checked;
      rewritten[i] = &storage->entries.back();
    } else {
      storage->entries.push_back(std::move(*cached));  // a final line with escapes: its text
    }
    snap.runs.push_back(view_of(storage->entries.back()));
  }
  if (runs_fd >= 0) ::close(runs_fd);
  if (bad_line) return full_scan();  // the index does not vouch for itself: trust nothing in it

  if (lock) {
    if (changed) {
      std::string text = index_header_line(header) + "\n";
      text.reserve(storage->index.file.text().size() + 256);
      for (std::size_t i = 0; i < lines.size(); ++i) {
        if (rewritten[i]) text += index_line(*rewritten[i]);
        else text.append(lines[i]);  // unchanged: its bytes as they were, no copy per line
        text += '\n';
      }
      write_index(ws, text);
    }
    clear_changes(ws, changes.markers);
  }
  snap.from_index = true;
  snap.storage = storage;
  return snap;
}

}  // namespace jamflow::campaign
