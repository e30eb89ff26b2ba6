// The workspace on disk: layout, run states decided from files, the index as a rebuildable
// cache, flock locks (including a dead holder's), the tidy table and status counts.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <optional>

#include "campaign/atomic_file.hpp"
#include "campaign/campaign.hpp"
#include "campaign/index_line.hpp"
#include "campaign/run_lock.hpp"
#include "campaign/run_state.hpp"
#include "campaign/workspace_index.hpp"
#include "campaign/workspace_layout.hpp"
#include "campaign/workspace_writer.hpp"
#include "sim/engine.hpp"
#include "test_support.hpp"

using namespace jamflow::campaign;
using jamflow::testing::read_json;
using jamflow::testing::read_text;
using jamflow::testing::ScratchDir;
using jamflow::testing::write_text;
namespace fs = std::filesystem;

namespace {

void make_h5(const fs::path& p) {
  const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Fclose(f);
}

/// Marks a registered run done the way the worker does: result, engine record, summary last.
void make_done(const fs::path& dir, const nlohmann::json& summary, const std::string& engine = jamflow::sim::engine_version()) {
  make_h5(dir / layout::result);
  write_text(dir / layout::engine, nlohmann::json{{"engine_version", engine}}.dump());
  write_text(dir / layout::summary, summary.dump());
}

std::vector<Campaign> four_runs(const ScratchDir& d) {
  write_text(d / "c.json", R"({"name": "four", "base": {"N": 32}, "sweep": {"product": [{"phi": [0.80, 0.81, 0.82, 0.83]}]}})");
  return load_campaigns(d / "c.json");
}

std::map<std::string, RunState> states(const fs::path& ws) {
  std::map<std::string, RunState> out;
  for (const auto& e : scan_workspace(ws, true)) out[e.id] = e.state;
  return out;
}

}  // namespace

TEST(Workspace, RegisterWritesLayoutOfDesign) {
  ScratchDir d;
  const auto cs = four_runs(d);
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  const auto rec = read_json(ws / "campaigns/four.json");
  EXPECT_EQ(rec["name"], "four");
  ASSERT_EQ(rec["runs"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rec["runs"][i], cs[0].runs[i].id);
    EXPECT_EQ(read_json(ws / "runs" / cs[0].runs[i].id / "params.json"), cs[0].runs[i].params);
  }
  const WorkspaceReader r(ws);
  EXPECT_EQ(r.campaign_names(), std::vector<std::string>{"four"});
  EXPECT_EQ(r.run_ids_of("four").size(), 4u);
  EXPECT_EQ(r.result_file(cs[0].runs[0].id), ws / "runs" / cs[0].runs[0].id / "result.h5");
  // Registering again changes nothing (same bytes, same registration time).
  const std::string before = read_text(ws / "campaigns/four.json");
  register_campaigns(cs, ws);
  EXPECT_EQ(read_text(ws / "campaigns/four.json"), before);
}

TEST(Workspace, StatesComeFromTheRunFiles) {
  ScratchDir d;
  const auto cs = four_runs(d);
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  const auto& runs = cs[0].runs;
  auto dir = [&](int i) { return layout::run_dir(ws, runs[i].id); };
  make_done(dir(0), {{"status", "done"}, {"P_star", {{"mean", 1.5}, {"err", 0.1}}}});
  write_text(dir(1) / layout::failure, R"({"status": "failed", "reason": "overlap blew up"})");
  make_done(dir(2), {{"status", "done"}}, "jamflow-sim 0.0.0 (old)");
  auto lock = RunLock::try_acquire(dir(3) / layout::lock);
  ASSERT_TRUE(lock.has_value());
  auto s = states(ws);
  EXPECT_EQ(s[runs[0].id], RunState::done);
  EXPECT_EQ(s[runs[1].id], RunState::failed);
  EXPECT_EQ(s[runs[2].id], RunState::stale);
  EXPECT_EQ(s[runs[3].id], RunState::running);
  lock.reset();
  EXPECT_EQ(states(ws)[runs[3].id], RunState::planned);

  // Corruption: an unreadable result, an unreadable summary, a missing params.json.
  write_text(dir(0) / layout::result, "not an HDF5 file");
  EXPECT_EQ(states(ws)[runs[0].id], RunState::corrupt);
  make_done(dir(3), {{"status", "done"}});
  write_text(dir(3) / layout::summary, "{\"status\": \"do");
  EXPECT_EQ(states(ws)[runs[3].id], RunState::corrupt);
  fs::remove(dir(1) / layout::params);
  const auto entries = scan_workspace(ws, true);
  const auto it = std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.id == runs[1].id; });
  ASSERT_NE(it, entries.end());
  EXPECT_EQ(it->state, RunState::corrupt);
  EXPECT_EQ(it->reason, "params.json is missing");
}

TEST(Workspace, IndexIsACacheThatAScanRebuilds) {
  ScratchDir d;
  const auto cs = four_runs(d);
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  make_done(layout::run_dir(ws, cs[0].runs[0].id), {{"status", "done"}});
  const auto first = scan_workspace(ws, true);
  ASSERT_TRUE(fs::exists(ws / "index.jsonl"));
  // The header line, then one line per run.
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(*std::make_unique<std::ifstream>(ws / "index.jsonl")), {}, '\n'), 5);
  fs::remove(ws / "index.jsonl");
  const auto rebuilt = scan_workspace(ws, true);
  ASSERT_EQ(rebuilt.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(rebuilt[i].id, first[i].id);
    EXPECT_EQ(rebuilt[i].state, first[i].state);
    EXPECT_EQ(rebuilt[i].campaign, "four");
  }
  // A cached "done" is not trusted once the files changed under it.
  write_text(ws / "index.jsonl", read_text(ws / "index.jsonl"));
  write_text(layout::run_dir(ws, cs[0].runs[0].id) / layout::result, "garbage");
  EXPECT_EQ(scan_workspace(ws, true)[0].state, RunState::corrupt);
  // A garbage index is ignored, not fatal.
  write_text(ws / "index.jsonl", "{not json\n[1,2]\n");
  EXPECT_EQ(scan_workspace(ws, true).size(), 4u);
}

TEST(RunLock, ExclusiveAndReleasedWhenTheHolderDies) {
  ScratchDir d;
  const fs::path lock_file = d / "lock";
  {
    auto a = RunLock::try_acquire(lock_file);
    ASSERT_TRUE(a);
    EXPECT_FALSE(RunLock::try_acquire(lock_file));
    EXPECT_TRUE(is_locked(lock_file));
  }
  EXPECT_FALSE(is_locked(lock_file));
  // A process holding the lock is SIGKILLed: its lock must not outlive it.
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    auto l = RunLock::try_acquire(lock_file);
    char c = l ? 'y' : 'n';
    (void)!::write(pipefd[1], &c, 1);
    ::pause();
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(pipefd[0], &c, 1), 1);
  ASSERT_EQ(c, 'y');
  EXPECT_TRUE(is_locked(lock_file));
  EXPECT_FALSE(RunLock::try_acquire(lock_file));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  EXPECT_FALSE(is_locked(lock_file));
  EXPECT_TRUE(RunLock::try_acquire(lock_file));
  ::close(pipefd[0]);
  ::close(pipefd[1]);
}

TEST(AtomicFile, ReplacesWholeFileAndLeavesNoTemporary) {
  ScratchDir d;
  write_file_atomic(d / "f.json", "old");
  write_file_atomic(d / "f.json", "new contents");
  EXPECT_EQ(read_text(d / "f.json"), "new contents");
  EXPECT_EQ(jamflow::testing::tree_of(d.path()), std::vector<std::string>{"f.json"});
  EXPECT_THROW(write_file_atomic(d / "no/such/dir/f", "x"), std::runtime_error);
}

TEST(Table, ColumnsOfTheSchemaAndOneRowPerDoneRun) {
  ScratchDir d;
  const auto cs = four_runs(d);
  write_text(d / "other.json", R"({"name": "other", "base": {"N": 32, "phi": 0.81}})");
  const auto other = load_campaigns(d / "other.json");
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  register_campaigns(other, ws);
  const nlohmann::json summary = {{"status", "done"},
                                  {"P_star", {{"mean", 12.5}, {"err", 0.25}}},
                                  {"Z", {{"mean", 3.0000000000000004}, {"err", 1e-20}}},
                                  {"zeta", 0.1}, {"t_c", 2.2}, {"gamma_dot", 5e-4}, {"steps", 1000},
                                  {"strain", 7.0}, {"wall_s", 1.5}, {"cpu_s", 1.25}, {"particle_steps_per_s", 2.5e6},
                                  {"P_star_err_resolved", true}, {"Z_err_resolved", false}};
  make_done(layout::run_dir(ws, cs[0].runs[1].id), summary);  // phi 0.81, shared with "other"
  make_done(layout::run_dir(ws, cs[0].runs[2].id), summary);
  const std::string csv = table_csv(WorkspaceReader(ws));
  std::istringstream lines(csv);
  std::string header, row1, row2, extra;
  std::getline(lines, header);
  std::getline(lines, row1);
  std::getline(lines, row2);
  EXPECT_FALSE(std::getline(lines, extra));
  EXPECT_EQ(header,
            "id,campaign,N,phi,e,tau_c,dispersity,size_ratio,small_fraction,dt,skin,restitution_calibration,threads,"
            "seed,initial_temperature,strain_equil,strain_sample,strain_max,target_rel_error,sample_every,measure,"
            "predecessor,P_star,P_star_err,eta_star,eta_star_err,T,T_err,T_star,T_star_err,Z,Z_err,pressure,"
            "pressure_err,shear_stress,shear_stress_err,viscosity,viscosity_err,omega,omega_err,collision_rate,"
            "collision_rate_err,tau_E_star,tau_E_star_err,tau_cE_star,tau_cE_star_err,tau_omega_star,"
            "tau_omega_star_err,tau_c_omega_star,tau_c_omega_star_err,mean_flow_energy_ratio,"
            "mean_flow_energy_ratio_err,zeta,t_c,gamma_dot,steps,strain,wall_s,cpu_s,particle_steps_per_s,"
            "P_star_err_resolved,eta_star_err_resolved,T_err_resolved,T_star_err_resolved,Z_err_resolved,"
            "collision_rate_err_resolved");
  EXPECT_EQ(row1, cs[0].runs[1].id +
                      ",four,32,0.81,0.9,0.00111,bi,0.5,0.8,0.2,0.2,none,1,1,auto,2,5,50,0,10,"
                      "stress;temperature;contacts;collisions,,12.5,0.25,,,,,,,3.0000000000000004,1e-20,,,,,,,,,,,,,,,,"
                      ",,,,,0.1,2.2,0.0005,1000,7,1.5,1.25,2500000,true,,,,false,");
  EXPECT_EQ(row2.substr(0, 16), cs[0].runs[2].id);
  // --campaign: only that campaign's runs, and the column says its name.
  const std::string only = table_csv(WorkspaceReader(ws), "other");
  EXPECT_EQ(std::count(only.begin(), only.end(), '\n'), 2);
  EXPECT_NE(only.find(cs[0].runs[1].id + ",other,32,0.81"), std::string::npos) << only;
}

TEST(Table, ByPointCombinesTheSeedsWithTheLargerOfBarsAndScatter) {
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "seeds", "base": {"N": 32}, "sweep": {"phi": [0.80, 0.81]}, "replicas": [1, 2]})");
  const auto cs = load_campaigns(d / "c.json");
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  auto run_of = [&](double phi, int seed) {
    for (const auto& r : cs[0].runs)
      if (std::abs(r.params["phi"].get<double>() - phi) < 1e-12 && r.params["seed"].get<int>() == seed) return r.id;
    ADD_FAILURE() << "no run phi " << phi << " seed " << seed;
    return std::string();
  };
  // phi 0.80: P* 10 ± 0.1 and 11 ± 0.1 (the scatter wins: SE 0.5 against √0.02/2; χ²/dof 50),
  // eta* 5 ± 1 and 5.1 ± 1 (the bars win: √2/2 against SE 0.05; χ²/dof 0.005), Z on seed 1 only.
  // P*'s bar resolved in seed 1 only; the phi 0.81 run predates the flags.
  auto summary = [](double P, double eta, bool z, std::optional<bool> resolved) {
    nlohmann::json s = {{"status", "done"}, {"P_star", {{"mean", P}, {"err", 0.1}}},
                        {"eta_star", {{"mean", eta}, {"err", 1.0}}}, {"strain", 8.0}, {"wall_s", 2.0}, {"cpu_s", 1.5}};
    if (z) s["Z"] = {{"mean", 0.2}, {"err", 0.01}};
    if (resolved) s["P_star_err_resolved"] = *resolved, s["eta_star_err_resolved"] = true;
    return s;
  };
  make_done(layout::run_dir(ws, run_of(0.80, 1)), summary(10, 5, true, true));
  make_done(layout::run_dir(ws, run_of(0.80, 2)), summary(11, 5.1, false, false));
  make_done(layout::run_dir(ws, run_of(0.81, 2)), summary(12, 6, false, std::nullopt));  // its seed 1 is not done
  std::istringstream lines(table_by_point_csv(WorkspaceReader(ws), "seeds"));
  std::string header_line, line;
  std::getline(lines, header_line);
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    if (!s.empty() && s.back() == ',') v.push_back("");
    return v;
  };
  const auto header = split(header_line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(lines, line)) rows.push_back(split(line));
  ASSERT_EQ(rows.size(), 2u);
  auto at = [&](std::size_t row, const std::string& col) {
    const auto it = std::find(header.begin(), header.end(), col);
    EXPECT_NE(it, header.end()) << col;
    return it == header.end() ? std::string() : rows[row].at(static_cast<std::size_t>(it - header.begin()));
  };
  EXPECT_EQ(std::count(header.begin(), header.end(), "seed"), 0);
  EXPECT_EQ(at(0, "n_seeds"), "2");
  EXPECT_EQ(at(0, "seeds"), "1;2");
  EXPECT_NEAR(std::stod(at(0, "P_star")), 10.5, 1e-12);
  EXPECT_NEAR(std::stod(at(0, "P_star_err")), 0.5, 1e-12);
  EXPECT_NEAR(std::stod(at(0, "P_star_chi2_dof")), 50, 1e-9);
  EXPECT_NEAR(std::stod(at(0, "eta_star")), 5.05, 1e-12);
  EXPECT_NEAR(std::stod(at(0, "eta_star_err")), std::sqrt(2.0) / 2, 1e-12);
  EXPECT_NEAR(std::stod(at(0, "eta_star_chi2_dof")), 0.005, 1e-12);
  EXPECT_EQ(at(0, "Z"), "0.2");  // one seed: its own value and bar, no χ²
  EXPECT_EQ(at(0, "Z_err"), "0.01");
  EXPECT_EQ(at(0, "Z_chi2_dof"), "");
  EXPECT_EQ(at(0, "T"), "");
  EXPECT_EQ(at(0, "cpu_s"), "3");
  EXPECT_EQ(at(1, "n_seeds"), "1");
  EXPECT_EQ(at(1, "seeds"), "2");
  EXPECT_EQ(at(1, "phi"), "0.81");
  EXPECT_EQ(at(1, "P_star_err"), "0.1");
  EXPECT_EQ(at(0, "P_star_resolved_runs"), "1");
  EXPECT_EQ(at(0, "eta_star_resolved_runs"), "2");
  EXPECT_EQ(at(0, "T_resolved_runs"), "");  // no run reports it
  EXPECT_EQ(at(1, "P_star_resolved_runs"), "");
}

TEST(Table, ByPointJoinsTheSeedsOfAContinuationChain) {
  // In a chain each seed's second run has its own predecessor: still one state point.
  ScratchDir d;
  write_text(d / "c.json", R"({"name": "chain", "base": {"N": 32}, "protocol": "continuation",
    "continuation_axis": "tau_c", "sweep": {"tau_c": [1e-3, 1e-4]}, "replicas": [1, 2]})");
  const auto cs = load_campaigns(d / "c.json");
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  ASSERT_EQ(cs[0].runs.size(), 4u);
  for (const auto& r : cs[0].runs)
    make_done(layout::run_dir(ws, r.id), {{"status", "done"}, {"P_star", {{"mean", 10.0}, {"err", 0.1}}}});
  const std::string csv = table_by_point_csv(WorkspaceReader(ws));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;  // header + one row per tau_c
  EXPECT_EQ(csv.find("predecessor"), std::string::npos);
  EXPECT_NE(csv.find(",2,1;2,"), std::string::npos) << csv;
}

TEST(Status, CountsByStateAndRowsPerRun) {
  ScratchDir d;
  const auto cs = four_runs(d);
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  make_done(layout::run_dir(ws, cs[0].runs[0].id), {{"status", "done"}});
  write_text(layout::run_dir(ws, cs[0].runs[1].id) / layout::failure, R"({"reason": "boom"})");
  const auto st = status_json(ws);
  EXPECT_EQ(st["total"], 4);
  EXPECT_EQ(st["counts"]["done"], 1);
  EXPECT_EQ(st["counts"]["failed"], 1);
  EXPECT_EQ(st["counts"]["planned"], 2);
  EXPECT_EQ(st["runs"][1]["reason"], "boom");
  EXPECT_EQ(st["runs"][0]["params"]["phi"].get<double>(), 0.8);
  const std::string text = status_text(st);
  EXPECT_NE(text.find("planned 2  running 0  done 1  failed 1  corrupt 0  stale 0"), std::string::npos) << text;
  EXPECT_NE(text.find(cs[0].runs[1].id), std::string::npos);
}

// `status --json` writes its text straight from the snapshot: it must be the same document
// as status_json, escapes in a failure reason and the label's string and nulls included.
TEST(Status, JsonTextIsTheSameDocument) {
  ScratchDir d;
  const auto cs = four_runs(d);
  const fs::path ws = d / "ws";
  register_campaigns(cs, ws);
  make_done(layout::run_dir(ws, cs[0].runs[0].id), {{"status", "done"}});
  write_text(layout::run_dir(ws, cs[0].runs[1].id) / layout::failure,
             R"({"reason": "overlap \"7\"\n\tC:\\tmp"})");
  for (int call = 0; call < 2; ++call) {  // the first call writes the index, the second reads it
    const auto doc = status_json(ws);
    const auto text = status_json_report(ws);
    EXPECT_EQ(nlohmann::json::parse(text), doc) << text;
    EXPECT_EQ(doc["runs"][1]["reason"], "overlap \"7\"\n\tC:\\tmp");
  }
}

// The label splitter: strings with escaped quotes and commas, nulls, and a short array.
TEST(IndexLine, LabelElementsAreJsonTokens) {
  using namespace jamflow::campaign;
  std::vector<std::string> tokens;
  for_each_label_element(R"([512,null,0.9,1.11e-05,"b\",i,]",3])",
                         [&](std::size_t k, std::string_view t) { tokens.push_back(std::to_string(k) + ":" + std::string(t)); });
  EXPECT_EQ(tokens, (std::vector<std::string>{"0:512", "1:null", "2:0.9", "3:1.11e-05", R"(4:"b\",i,]")", "5:3"}));
  tokens.clear();
  for_each_label_element("[1,2]", [&](std::size_t, std::string_view t) { tokens.emplace_back(t); });
  EXPECT_EQ(tokens, (std::vector<std::string>{"1", "2"}));
  tokens.clear();
  for_each_label_element("[]", [&](std::size_t, std::string_view t) { tokens.emplace_back(t); });
  EXPECT_TRUE(tokens.empty());  // an index line written for a run without parameters
  const auto cells = label_cells(R"([512,null,0.9,1.11e-05,"bi",3])");
  EXPECT_EQ(cells, (std::array<std::string, 6>{"512", "-", "0.9", "1.11e-05", "bi", "3"}));
}

// An index line reads back as the entry it was written from, escapes in the failure reason
// included, and its view carries the same fields (one grammar serves both readers).
TEST(IndexLine, RoundTripsAnEntryWithEscapesInTheReason) {
  using namespace jamflow::campaign;
  IndexEntry e;
  e.id = "0123456789abcdef";
  e.campaign = "P_eta_poly_e0.9-quick";
  e.state = RunState::failed;
  e.reason = "overlap 0.31 at step 12 \"particle 7\"\n\tpath C:\\tmp";
  e.engine = "jamflow-sim 0.1.0 (revision 3)";
  e.has_checkpoint = true;
  e.stamp = {1700000000123456789, 4096, -1, 321};
  e.label = "[512,0.85,0.9,0.000111,\"bi\",1]";
  const std::string line = index_line(e);
  const auto back = parse_index_line(line);
  ASSERT_TRUE(back) << line;
  EXPECT_EQ(back->id, e.id);
  EXPECT_EQ(back->campaign, e.campaign);
  EXPECT_EQ(back->state, e.state);
  EXPECT_EQ(back->reason, e.reason);
  EXPECT_EQ(back->engine, e.engine);
  EXPECT_EQ(back->has_checkpoint, e.has_checkpoint);
  EXPECT_EQ(back->stamp, e.stamp);
  EXPECT_EQ(back->label, e.label);
  const auto view = parse_index_view(line);
  ASSERT_TRUE(view);
  EXPECT_TRUE(view->escaped);
  EXPECT_EQ(view->stamp, e.stamp);
  EXPECT_EQ(view->id, e.id);
  EXPECT_FALSE(parse_index_line(line.substr(0, line.size() - 1)));  // truncated: not trusted
}
