#pragma once
// A workspace written by hand in the DESIGN.md §6 layout, for report tests: runs/<id>/
// params.json (fully resolved, through sim), summary.json, engine.json and an empty but valid
// result.h5 (what makes a run "done" for campaign::WorkspaceReader), and
// campaigns/<name>.json listing the run ids.

#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"
#include "sim/engine.hpp"

namespace jamflow::testing {

class SyntheticWorkspace {
 public:
  explicit SyntheticWorkspace(const std::string& tag) {
    dir_ = std::filesystem::temp_directory_path() /
           ("jamflow-reports-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "campaigns");
    std::filesystem::create_directories(dir_ / "runs");
  }
  ~SyntheticWorkspace() { std::filesystem::remove_all(dir_); }
  const std::filesystem::path& dir() const { return dir_; }

  /// A done run with parameters `params` (on top of sim's defaults) and observables
  /// {name: {mean, err}}; returns its id.
  std::string add_done_run(const nlohmann::json& params,
                           const std::map<std::string, std::pair<double, double>>& observables,
                           double steps = 1000, double wall_s = 2) {
    const nlohmann::json resolved = sim::parameters_to_json(sim::parameters_from_json(params));
    const std::string id = campaign::run_id(resolved);
    const auto run = dir_ / "runs" / id;
    std::filesystem::create_directories(run);
    write(run / "params.json", resolved.dump(2));
    write(run / "engine.json", nlohmann::json{{"engine_version", sim::engine_version()}}.dump());
    nlohmann::json summary = resolved;
    for (const auto& [k, v] : observables) summary[k] = {{"mean", v.first}, {"err", v.second}};
    summary["steps"] = steps;
    summary["wall_s"] = wall_s;
    summary["status"] = "done";
    const hid_t f = H5Fcreate((run / "result.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    write(run / "summary.json", summary.dump(2));
    return id;
  }

  /// A run that exists only as parameters (planned): makes its campaign partial.
  std::string add_planned_run(const nlohmann::json& params) {
    const nlohmann::json resolved = sim::parameters_to_json(sim::parameters_from_json(params));
    const std::string id = campaign::run_id(resolved);
    std::filesystem::create_directories(dir_ / "runs" / id);
    write(dir_ / "runs" / id / "params.json", resolved.dump(2));
    return id;
  }

  void add_campaign(const std::string& name, const std::vector<std::string>& ids,
                    const std::string& description = "synthetic") {
    write(dir_ / "campaigns" / (name + ".json"),
          nlohmann::json{{"name", name}, {"description", description}, {"registered", 1},
                         {"runs", ids}}.dump(2));
  }

 private:
  static void write(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }
  std::filesystem::path dir_;
};

}  // namespace jamflow::testing
