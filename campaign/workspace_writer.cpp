#include "campaign/workspace_writer.hpp"

#include <chrono>

#include <fmt/format.h>

#include "campaign/atomic_file.hpp"
#include "campaign/index_changes.hpp"
#include "campaign/problems.hpp"
#include "campaign/workspace_layout.hpp"

namespace jamflow::campaign {

namespace fs = std::filesystem;

void register_campaigns(const std::vector<Campaign>& campaigns, const fs::path& ws) {
  fs::create_directories(layout::runs_dir(ws));
  fs::create_directories(layout::campaigns_dir(ws));
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::vector<Problem> problems;
  bool wrote = false;
  for (const auto& c : campaigns) {
    for (const auto& r : c.runs) {
      const fs::path dir = layout::run_dir(ws, r.id);
      const fs::path params = dir / layout::params;
      if (auto text = read_file(params)) {
        auto old = nlohmann::json::parse(*text, nullptr, false);
        if (!old.is_discarded() && old != r.params)
          problems.push_back({params.string(), "/", old.dump(),
                              fmt::format("run {} of campaign {} has other parameters here: {}", r.id, c.name,
                                          r.params.dump())});
        continue;  // an unreadable params.json is reported as corrupt by status, not overwritten
      }
      fs::create_directories(dir);
      write_file_atomic(params, r.params.dump(2) + "\n");
      wrote = true;
    }
    nlohmann::json record = {{"name", c.name},
                             {"description", c.description},
                             {"file", c.file.string()},
                             {"registered", now},
                             {"run", c.run_controls},
                             {"source", c.source},
                             {"runs", nlohmann::json::array()}};
    for (const auto& r : c.runs) record["runs"].push_back(r.id);
    const fs::path file = layout::campaign_file(ws, c.name);
    if (auto text = read_file(file)) {
      auto old = nlohmann::json::parse(*text, nullptr, false);
      if (!old.is_discarded() && old.contains("registered")) record["registered"] = old["registered"];
      if (!old.is_discarded() && old == record) continue;
    }
    write_file_atomic(file, record.dump(2) + "\n");
    wrote = true;
  }
  // New runs or campaigns: the index's order and campaign column are out of date.
  if (wrote) mark_changed(ws, whole_workspace);
  if (!problems.empty()) throw InputError(std::move(problems));
}

}  // namespace jamflow::campaign
