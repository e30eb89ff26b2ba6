#pragma once
// The workspace index (WORKSPACE/index.jsonl): one line per run with its last known state and
// the stamps of its final files. It is a cache: scan_workspace() trusts a line only while the
// run's files still carry the same stamps, re-inspects the run otherwise, and rewrites the
// index when something changed. snapshot_workspace() (what `status` reads) goes further: while
// the index is fresh (index_line.hpp's header, index_changes.hpp's markers) it trusts every
// final line without a stat. Deleting index.jsonl is always safe.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/run_state.hpp"

namespace jamflow::campaign {

struct IndexEntry {
  std::string id;
  std::string campaign;   ///< first campaign (by registration) that lists the run
  RunState state = RunState::planned;
  std::string reason;
  std::string engine;
  bool has_checkpoint = false;
  FileStamp stamp;
  std::string label;      ///< JSON array [N, phi, e, tau_c, dispersity, seed] (index_line.hpp)
};

struct CampaignEntry {
  std::string name;
  double registered = 0;  ///< unix time of the first `jamflow run` of it
  std::vector<std::string> runs;
};

/// The label as an object {"N": ..., "phi": ...} (keys of unknown values left out).
nlohmann::json label_object(std::string_view label);

/// Campaigns recorded in WORKSPACE/campaigns/, in registration order.
std::vector<CampaignEntry> read_campaign_entries(const std::filesystem::path& ws);

/// Every run of the workspace with its current state, in campaign order (runs of no campaign
/// last). With `write_index`, refreshes index.jsonl if it was missing or out of date.
/// With `quick`, a run cached as done whose summary.json is unchanged is trusted without a
/// stat of result.h5 (one stat per run instead of two: what keeps `status` fast on 100 000
/// runs); `run`, `table` and the reader always check both.
std::vector<IndexEntry> scan_workspace(const std::filesystem::path& ws, bool write_index, bool quick = false);

/// One run as `status` shows it; the views point into the WorkspaceSnapshot that holds it.
struct RunView {
  std::string_view id, campaign, reason, label;
  RunState state = RunState::planned;
  bool has_checkpoint = false;
};

/// Every run's state in index order, for `status`. When the index is fresh (same engine, same
/// runs/ and campaigns/ stamps as when written, no "workspace" change marker), only the runs
/// it cannot vouch for are looked at: those not final (lock, checkpoint, stamps), corrupt ones,
/// and those a change marker names. Otherwise it is scan_workspace(ws, true, true). The index
/// is rewritten when something it caches changed.
struct WorkspaceSnapshot {
  std::vector<RunView> runs;
  bool from_index = false;       ///< the fresh-index path was taken
  std::size_t runs_checked = 0;  ///< runs whose files were stat'ed or read: the counted work
  std::shared_ptr<const void> storage;  ///< owns what the views point into
};
WorkspaceSnapshot snapshot_workspace(const std::filesystem::path& ws);

}  // namespace jamflow::campaign
