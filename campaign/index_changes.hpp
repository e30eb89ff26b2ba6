#pragma once
// Change markers: how `status` knows the index is fresh without a stat per run.
//
// Whoever changes what the index caches marks it: the worker after it changes a run's final
// files (done, failed, set aside, cleared for a retry), registration after it adds runs or
// campaigns. A marker is an empty file WORKSPACE/index.changes/<what>.<pid>.<random>, where
// <what> is a run id or "workspace" (everything may have changed). Each name is new, so a
// change made while an index writer scans leaves a marker the writer did not list, and the
// writer deletes only the markers it listed before its scan (under index.lock). Deleting
// index.changes/ or index.jsonl is always safe: the next call scans every run.

#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace jamflow::campaign {

/// Marks run `id` (or "workspace") changed. Never throws: when no marker can be written, the
/// index is removed instead, so it cannot be trusted stale.
void mark_changed(const std::filesystem::path& ws, std::string_view what) noexcept;
inline constexpr std::string_view whole_workspace = "workspace";

struct PendingChanges {
  std::vector<std::string> markers;         ///< file names, to delete once the index has them
  std::unordered_set<std::string> runs;     ///< ids named by them
  bool workspace = false;                   ///< a "workspace" marker: trust no cached line
};
PendingChanges pending_changes(const std::filesystem::path& ws);
/// Deletes the listed markers (the index written since includes what they announced).
void clear_changes(const std::filesystem::path& ws, const std::vector<std::string>& markers);

}  // namespace jamflow::campaign
