#include "campaign/run_state.hpp"

#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include <hdf5.h>

#include <cstdio>

#include "campaign/atomic_file.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/workspace_layout.hpp"
#include "jamflow/version.hpp"
#include "sim/engine.hpp"

namespace jamflow::campaign {

namespace {

std::int64_t mtime_ns(const struct stat& st) {
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
}

std::optional<nlohmann::json> read_json(const std::filesystem::path& p, bool& exists) {
  auto text = read_file(p);
  exists = text.has_value();
  if (!text) return std::nullopt;
  auto j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

}  // namespace

std::string to_string(RunState s) {
  switch (s) {
    case RunState::planned: return "planned";
    case RunState::running: return "running";
    case RunState::done: return "done";
    case RunState::failed: return "failed";
    case RunState::corrupt: return "corrupt";
    case RunState::stale: return "stale";
  }
  return "unknown";
}

namespace {
/// The stamp rule, whatever the way of calling stat: a done run is known by its summary and
/// result, any other by its failure record and parameters.
template <class StatFn>
FileStamp make_stamp(StatFn&& stat_file, bool with_result = true) {
  FileStamp s;
  struct stat st {};
  if (stat_file(layout::summary, &st) == 0) {
    s.summary_mtime_ns = mtime_ns(st);
    if (with_result && stat_file(layout::result, &st) == 0) s.result_size = st.st_size;
    return s;
  }
  if (stat_file(layout::failure, &st) == 0) s.failure_mtime_ns = mtime_ns(st);
  if (stat_file(layout::params, &st) == 0) s.params_size = st.st_size;
  return s;
}
}  // namespace

FileStamp stamp_of(const std::filesystem::path& dir) {
  return make_stamp([&](const char* f, struct stat* st) { return ::stat((dir / f).c_str(), st); });
}

FileStamp stamp_at(int runs_dirfd, const std::string& id, bool with_result) {
  // Relative to an open runs/ directory: two path components to look up instead of the
  // whole path, which is most of the cost of `status` on a large workspace.
  char rel[512];
  return make_stamp([&](const char* f, struct stat* st) {
    std::snprintf(rel, sizeof rel, "%s/%s", id.c_str(), f);
    return ::fstatat(runs_dirfd, rel, st, 0);
  }, with_result);
}

bool hdf5_readable(const std::filesystem::path& file) {
  if (::access(file.c_str(), R_OK) != 0) return false;
  // HDF5 prints its error stack on a failed open; a corrupt file is a reported state here.
  H5E_auto2_t old_func = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  if (f < 0) return false;
  H5Fclose(f);
  return true;
}

nlohmann::json engine_record() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return {{"engine_version", sim::engine_version()},
          {"jamflow_version", jamflow::version},
          {"git_commit", jamflow::git_commit},
          {"build_type", jamflow::build_type},
          {"host", host}};
}

RunInspection inspect_run(const std::filesystem::path& dir, const std::string& current_engine) {
  RunInspection r;
  r.stamp = stamp_of(dir);
  bool exists = false;
  if (auto p = read_json(dir / layout::params, exists)) {
    r.params = std::move(*p);
  } else {
    r.state = RunState::corrupt;
    r.reason = exists ? "params.json is not valid JSON" : "params.json is missing";
    return r;
  }
  if (auto e = read_json(dir / layout::engine, exists); e && e->is_object())
    r.engine = e->value("engine_version", std::string());
  r.has_checkpoint = std::filesystem::exists(dir / layout::checkpoint) ||
                     std::filesystem::exists(dir / layout::checkpoint_prev);
  if (r.stamp.summary_mtime_ns >= 0) {
    auto s = read_json(dir / layout::summary, exists);
    if (!s || !s->is_object()) {
      r.state = RunState::corrupt;
      r.reason = "summary.json is not valid JSON";
    } else if (!hdf5_readable(dir / layout::result)) {
      r.state = RunState::corrupt;
      r.reason = "result.h5 is missing or unreadable";
      r.summary = std::move(*s);
    } else if (r.engine != current_engine) {
      r.state = RunState::stale;
      r.reason = r.engine.empty() ? "no engine version recorded"
                                  : "computed by engine " + r.engine + ", current is " + current_engine;
      r.summary = std::move(*s);
    } else {
      r.state = RunState::done;
      r.summary = std::move(*s);
    }
    return r;
  }
  if (r.stamp.failure_mtime_ns >= 0) {
    r.state = RunState::failed;
    auto f = read_json(dir / layout::failure, exists);
    if (f && f->is_object()) {
      if (f->contains("reason") && (*f)["reason"].is_string()) r.reason = (*f)["reason"].get<std::string>();
      else if (f->contains("failure")) r.reason = (*f)["failure"].dump();
      else r.reason = "failed";
    } else {
      r.reason = "failure.json unreadable";
    }
    return r;
  }
  r.state = is_locked(dir / layout::lock) ? RunState::running : RunState::planned;
  return r;
}

}  // namespace jamflow::campaign
