// WorkspaceReader: the read-only view reports, `status` and `table` use. It never writes.
#include <algorithm>

#include "campaign/atomic_file.hpp"
#include "campaign/campaign.hpp"
#include "campaign/workspace_index.hpp"
#include "campaign/workspace_layout.hpp"

namespace jamflow::campaign {

WorkspaceReader::WorkspaceReader(std::filesystem::path dir) : dir_(std::move(dir)) {}

std::vector<RunRecord> WorkspaceReader::runs() const {
  std::vector<RunRecord> out;
  for (const auto& e : scan_workspace(dir_, false)) {
    RunRecord r{e.id, e.state, e.campaign, e.reason, nlohmann::json(), nlohmann::json()};
    if (auto text = read_file(run_dir(e.id) / layout::params))
      r.params = nlohmann::json::parse(*text, nullptr, false);
    if (r.params.is_discarded()) r.params = nullptr;
    if (e.state == RunState::done || e.state == RunState::stale) {
      if (auto text = read_file(run_dir(e.id) / layout::summary))
        r.summary = nlohmann::json::parse(*text, nullptr, false);
      if (r.summary.is_discarded()) r.summary = nullptr;
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::string> WorkspaceReader::campaign_names() const {
  std::vector<std::string> names;
  for (const auto& c : read_campaign_entries(dir_)) names.push_back(c.name);
  return names;
}

std::vector<std::string> WorkspaceReader::run_ids_of(const std::string& campaign_name) const {
  for (const auto& c : read_campaign_entries(dir_))
    if (c.name == campaign_name) return c.runs;
  return {};
}

std::filesystem::path WorkspaceReader::run_dir(const std::string& id) const { return layout::run_dir(dir_, id); }
std::filesystem::path WorkspaceReader::result_file(const std::string& id) const {
  return run_dir(id) / layout::result;
}

}  // namespace jamflow::campaign
