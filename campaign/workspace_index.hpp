#pragma once
// The workspace index (WORKSPACE/index.jsonl): one line per run with its last known state and
// the stamps of its final files. It is a cache: scan_workspace() trusts a line only while the
// run's files still carry the same stamps, re-inspects the run otherwise, and rewrites the
// index when something changed. Deleting index.jsonl is always safe.

#include <filesystem>
#include <map>
#include <string>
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
nlohmann::json label_object(const IndexEntry& e);

/// Campaigns recorded in WORKSPACE/campaigns/, in registration order.
std::vector<CampaignEntry> read_campaign_entries(const std::filesystem::path& ws);

/// Every run of the workspace with its current state, in campaign order (runs of no campaign
/// last). With `write_index`, refreshes index.jsonl if it was missing or out of date.
/// With `quick`, a run cached as done whose summary.json is unchanged is trusted without a
/// stat of result.h5 (one stat per run instead of two: what keeps `status` fast on 100 000
/// runs); `run`, `table` and the reader always check both.
std::vector<IndexEntry> scan_workspace(const std::filesystem::path& ws, bool write_index, bool quick = false);

}  // namespace jamflow::campaign
