// What `status` looks at when the index is fresh, counted instead of timed (speed is measured
// by bench/bench_status): no finished run's files while nothing marked it changed; the runs
// not final, corrupt or marked every time; a full scan after registration, a new run
// directory, or another engine in the index's header.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "campaign/campaign.hpp"
#include "campaign/index_changes.hpp"
#include "campaign/workspace_index.hpp"
#include "campaign/workspace_layout.hpp"
#include "campaign/workspace_writer.hpp"
#include "sim/engine.hpp"
#include "test_support.hpp"

using namespace jamflow::campaign;
using jamflow::testing::read_text;
using jamflow::testing::ScratchDir;
using jamflow::testing::write_text;
namespace fs = std::filesystem;

namespace {

/// Marks a registered run done the way the worker does: result, engine record, summary last.
void make_done(const fs::path& dir) {
  const hid_t f = H5Fcreate((dir / layout::result).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Fclose(f);
  write_text(dir / layout::engine, nlohmann::json{{"engine_version", jamflow::sim::engine_version()}}.dump());
  write_text(dir / layout::summary, R"({"status": "done"})");
}

std::map<std::string, RunState> states_of(const WorkspaceSnapshot& s) {
  std::map<std::string, RunState> out;
  for (const auto& r : s.runs) out[std::string(r.id)] = r.state;
  return out;
}

struct Fixture {
  ScratchDir d;
  fs::path ws = d / "ws";
  std::vector<std::string> ids;
  fs::path dir(int i) const { return layout::run_dir(ws, ids.at(static_cast<std::size_t>(i))); }

  /// Four runs: two done, one failed, one planned; one snapshot taken, so the index is fresh.
  Fixture() {
    write_text(d / "c.json", R"({"name": "four", "base": {"N": 32, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01},
      "sweep": {"product": [{"phi": [0.80, 0.81, 0.82, 0.83]}]}})");
    const auto cs = load_campaigns(d / "c.json");
    register_campaigns(cs, ws);
    for (const auto& r : cs[0].runs) ids.push_back(r.id);
    make_done(dir(0));
    make_done(dir(1));
    write_text(dir(2) / layout::failure, R"({"reason": "overlap blew up"})");
    const auto first = snapshot_workspace(ws);
    EXPECT_FALSE(first.from_index);  // registered since: everything is looked at
    EXPECT_EQ(first.runs_checked, 4u);
  }
};

}  // namespace

TEST(IndexFreshness, FinishedRunsAreTrustedUntilMarked) {
  Fixture f;
  auto s = snapshot_workspace(f.ws);
  EXPECT_TRUE(s.from_index);
  EXPECT_EQ(s.runs_checked, 1u) << "only the planned run is looked at";
  EXPECT_EQ(states_of(s)[f.ids[0]], RunState::done);
  EXPECT_EQ(states_of(s)[f.ids[2]], RunState::failed);
  ASSERT_EQ(s.runs.size(), 4u);
  EXPECT_EQ(s.runs[2].reason, "overlap blew up");
  EXPECT_EQ(s.runs[0].campaign, "four");

  // A retry clears the failure and marks the run (as the worker does): seen at once.
  fs::remove(f.dir(2) / layout::failure);
  mark_changed(f.ws, f.ids[2]);
  EXPECT_EQ(pending_changes(f.ws).runs.count(f.ids[2]), 1u);
  s = snapshot_workspace(f.ws);
  EXPECT_TRUE(s.from_index);
  EXPECT_EQ(s.runs_checked, 2u);
  EXPECT_EQ(states_of(s)[f.ids[2]], RunState::planned);
  EXPECT_TRUE(pending_changes(f.ws).markers.empty()) << "the index now holds the change";

  // A planned run that finished is seen even without a marker (a worker killed right after
  // writing its summary): runs not final are always looked at.
  make_done(f.dir(3));
  s = snapshot_workspace(f.ws);
  EXPECT_EQ(states_of(s)[f.ids[3]], RunState::done);
  s = snapshot_workspace(f.ws);
  EXPECT_TRUE(s.from_index);
  EXPECT_EQ(s.runs_checked, 1u) << "only run 2 is still planned";
}

TEST(IndexFreshness, CorruptRunsAreLookedAtEveryTime) {
  Fixture f;
  write_text(f.dir(0) / layout::result, "overwritten by a bad disk");
  mark_changed(f.ws, f.ids[0]);
  auto s = snapshot_workspace(f.ws);
  EXPECT_EQ(states_of(s)[f.ids[0]], RunState::corrupt);
  s = snapshot_workspace(f.ws);
  EXPECT_TRUE(s.from_index);
  EXPECT_EQ(s.runs_checked, 2u) << "the corrupt and the planned run";
  EXPECT_EQ(s.runs[0].reason, "result.h5 is missing or unreadable");
}

TEST(IndexFreshness, RegistrationNewRunsAndAnotherEngineScanEverything) {
  Fixture f;
  EXPECT_TRUE(snapshot_workspace(f.ws).from_index);
  // Registering a campaign (new runs) leaves a "workspace" marker.
  write_text(f.d / "more.json", R"({"name": "more", "base": {"N": 32, "phi": 0.7, "strain_equil": 0.2, "strain_sample": 0.5, "tau_c": 0.01}})");
  register_campaigns(load_campaigns(f.d / "more.json"), f.ws);
  auto s = snapshot_workspace(f.ws);
  EXPECT_FALSE(s.from_index);
  EXPECT_EQ(s.runs.size(), 5u);
  EXPECT_EQ(s.runs[4].campaign, "more");
  EXPECT_TRUE(snapshot_workspace(f.ws).from_index);

  // A run directory made by hand changes runs/ itself. File times are coarse (a kernel tick),
  // so within one tick of the index's scan the time may not move: then move it, as any later
  // moment would (jamflow's own writers leave markers instead of relying on times).
  const auto before = fs::last_write_time(f.ws / "runs");
  fs::create_directories(f.ws / "runs/0123456789abcdef");
  if (fs::last_write_time(f.ws / "runs") == before)
    fs::last_write_time(f.ws / "runs", before + std::chrono::milliseconds(1));
  s = snapshot_workspace(f.ws);
  EXPECT_FALSE(s.from_index);
  EXPECT_EQ(s.runs.size(), 6u);
  EXPECT_EQ(states_of(s)["0123456789abcdef"], RunState::corrupt);

  // An index written by another engine vouches for nothing.
  const std::string index = read_text(layout::index_file(f.ws));
  const auto at = index.find(jamflow::sim::engine_version());
  ASSERT_NE(at, std::string::npos);
  write_text(layout::index_file(f.ws), index.substr(0, at) + "jamflow-sim 0.0.0 (old)" +
                                           index.substr(at + jamflow::sim::engine_version().size()));
  EXPECT_FALSE(snapshot_workspace(f.ws).from_index);
  EXPECT_TRUE(snapshot_workspace(f.ws).from_index);

  // A deleted index is rebuilt by a scan.
  fs::remove(layout::index_file(f.ws));
  EXPECT_FALSE(snapshot_workspace(f.ws).from_index);
  EXPECT_TRUE(snapshot_workspace(f.ws).from_index);
}

TEST(IndexFreshness, TheWorkerMarksWhatItRan) {
  Fixture f;
  WorkerOptions o;
  o.workspace = f.ws;
  o.run_ids = {f.ids[3]};
  ASSERT_EQ(run_worker(o), 0);
  EXPECT_EQ(pending_changes(f.ws).runs.count(f.ids[3]), 1u);
  const auto s = snapshot_workspace(f.ws);
  EXPECT_TRUE(s.from_index);
  EXPECT_EQ(states_of(s)[f.ids[3]], RunState::done);
}
