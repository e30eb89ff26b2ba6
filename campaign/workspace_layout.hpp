#pragma once
// Where everything lives in a workspace (DESIGN.md §6). One place, so no file name is spelt
// twice.

#include <filesystem>
#include <string>

namespace jamflow::campaign::layout {

namespace fs = std::filesystem;

inline fs::path index_file(const fs::path& ws) { return ws / "index.jsonl"; }
inline fs::path index_lock(const fs::path& ws) { return ws / "index.lock"; }
/// Change markers not yet in the index (index_changes.hpp).
inline fs::path index_changes_dir(const fs::path& ws) { return ws / "index.changes"; }
inline fs::path campaigns_dir(const fs::path& ws) { return ws / "campaigns"; }
inline fs::path campaign_file(const fs::path& ws, const std::string& name) { return campaigns_dir(ws) / (name + ".json"); }
inline fs::path runs_dir(const fs::path& ws) { return ws / "runs"; }
inline fs::path run_dir(const fs::path& ws, const std::string& id) { return runs_dir(ws) / id; }
inline fs::path slurm_dir(const fs::path& ws) { return ws / "slurm"; }
inline fs::path slurm_jobs(const fs::path& ws) { return slurm_dir(ws) / "jobs.json"; }

// Files inside runs/<id>/.
inline constexpr const char* params = "params.json";
inline constexpr const char* lock = "lock";
inline constexpr const char* checkpoint = "checkpoint.h5";
inline constexpr const char* checkpoint_prev = "checkpoint.prev.h5";
inline constexpr const char* result = "result.h5";
inline constexpr const char* failure = "failure.json";
inline constexpr const char* summary = "summary.json";  ///< written last: done exactly when present
inline constexpr const char* engine = "engine.json";    ///< engine version and build, outside the id
inline constexpr const char* progress = "progress.json";  ///< latest progress of a running run
inline constexpr const char* attempts = "attempts.json";  ///< every execution: pid, host, times, outcome

}  // namespace jamflow::campaign::layout
