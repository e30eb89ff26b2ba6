#pragma once
// The state of one run, decided from its files alone (the workspace's files are the truth;
// the index and the scheduler are only caches and hints).

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"

namespace jamflow::campaign {

/// What a directory listing says about a run's final files, to tell whether a cached state
/// is still valid without reading them.
struct FileStamp {
  std::int64_t summary_mtime_ns = -1;  ///< -1: absent
  std::int64_t result_size = -1;
  std::int64_t failure_mtime_ns = -1;
  std::int64_t params_size = -1;  ///< a vanished or rewritten params.json is corruption
  bool operator==(const FileStamp&) const = default;
};
FileStamp stamp_of(const std::filesystem::path& run_dir);
/// The same stamp, with stat relative to an open file descriptor of WORKSPACE/runs.
/// `with_result` false: a present summary.json is not followed by a stat of result.h5.
FileStamp stamp_at(int runs_dirfd, const std::string& id, bool with_result = true);

struct RunInspection {
  RunState state = RunState::planned;
  std::string reason;        ///< failure, corruption or staleness diagnostic
  bool has_checkpoint = false;
  std::string engine;        ///< engine_version recorded in engine.json ("" if none)
  nlohmann::json params;     ///< params.json (null when unreadable)
  nlohmann::json summary;    ///< summary.json when done or stale
  FileStamp stamp;
};

/// Reads the run's files: params.json, summary.json (+ result.h5 must open as HDF5),
/// failure.json, engine.json, and probes the lock.
RunInspection inspect_run(const std::filesystem::path& run_dir, const std::string& current_engine);

/// The JSON written to runs/<id>/engine.json: engine version and jamflow build.
nlohmann::json engine_record();

/// True when `file` opens as an HDF5 file (a truncated or overwritten file does not).
bool hdf5_readable(const std::filesystem::path& file);

}  // namespace jamflow::campaign
