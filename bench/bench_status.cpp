// `jamflow status` on a synthetic workspace of many done runs (issue 4: under 1 s for 100 000
// runs once the index exists). Speed is measured here, never asserted by a test.
//
//   build-campaign/bench/bench_status                       # 100 000 runs
//   JAMFLOW_BENCH_RUNS=20000 build-campaign/bench/bench_status
//
// The workspace is built once in JAMFLOW_BENCH_WORKSPACE (default
// $TMPDIR/jamflow-bench-status-<runs>) and kept for the next call: building 100 000 run
// directories takes minutes. Its runs' files are hard links of one set of small files, so it
// costs directories, not data. The same workspace serves for timing the command itself:
//
//   /usr/bin/time build-campaign/jamflow status --workspace /tmp/jamflow-bench-status-100000 >/dev/null
//
// Google Benchmark reports wall ("Time") and process CPU ("CPU") per call. BM_StatusText is
// `jamflow status` with a fresh index; BM_StatusTextFullScan the same when the index must be
// checked run by run (after a registration, or with a stale header); BM_StatusJson `--json`.

#include <benchmark/benchmark.h>
#include <hdf5.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"
#include "campaign/index_changes.hpp"
#include "campaign/sha256.hpp"
#include "sim/engine.hpp"

namespace fs = std::filesystem;
using namespace jamflow;

namespace {

int run_count() {
  const char* v = std::getenv("JAMFLOW_BENCH_RUNS");
  return v ? std::atoi(v) : 100000;
}

fs::path workspace_path() {
  if (const char* v = std::getenv("JAMFLOW_BENCH_WORKSPACE")) return v;
  return fs::temp_directory_path() / ("jamflow-bench-status-" + std::to_string(run_count()));
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

/// The workspace of `n` done runs of one campaign, built unless a complete one is there.
const fs::path& workspace() {
  static const fs::path ws = [] {
    const fs::path ws = workspace_path();
    const int n = run_count();
    if (fs::exists(ws / ".complete")) return ws;
    // Only a half-built workspace of this benchmark is ever removed, never someone's real one.
    if (fs::exists(ws) && !fs::exists(ws / ".bench-status")) {
      std::cerr << "bench_status: " << ws << " exists and is not a benchmark workspace; set JAMFLOW_BENCH_WORKSPACE\n";
      std::exit(2);
    }
    std::cerr << "bench_status: building " << n << " runs in " << ws << " (once)\n";
    fs::remove_all(ws);
    fs::create_directories(ws);
    write_text(ws / ".bench-status", "");
    // ext4 allows 65 000 links per inode: a fresh set of prototype files every 50 000 runs.
    auto make_proto = [&](int k) {
      const fs::path proto = ws / ("proto" + std::to_string(k));
      fs::create_directories(proto);
      const hid_t f = H5Fcreate((proto / "result.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
      H5Fclose(f);
      write_text(proto / "engine.json", nlohmann::json{{"engine_version", sim::engine_version()}}.dump());
      write_text(proto / "summary.json", R"({"status": "done"})");
      write_text(proto / "params.json", sim::parameters_to_json(sim::Parameters{}).dump());
      return proto;
    };
    fs::path proto;
    nlohmann::json campaign = {{"name", "big"}, {"registered", 1.0}, {"runs", nlohmann::json::array()}};
    for (int i = 0; i < n; ++i) {
      if (i % 50000 == 0) proto = make_proto(i / 50000);
      const std::string id = campaign::sha256_hex(std::to_string(i)).substr(0, 16);
      const fs::path dir = ws / "runs" / id;
      fs::create_directories(dir);
      for (const char* file : {"params.json", "engine.json", "summary.json", "result.h5"})
        fs::create_hard_link(proto / file, dir / file);
      campaign["runs"].push_back(id);
    }
    fs::create_directories(ws / "campaigns");
    write_text(ws / "campaigns/big.json", campaign.dump());
    campaign::status_report(ws);  // the first call inspects every run and writes the index
    write_text(ws / ".complete", "");
    return ws;
  }();
  return ws;
}

/// What `jamflow status` does: the text report, index present and fresh.
void BM_StatusText(benchmark::State& state) {
  const fs::path& ws = workspace();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = campaign::status_report(ws);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["runs"] = run_count();
  state.counters["bytes"] = static_cast<double>(bytes);
}

/// `status` when the index cannot vouch for itself (a "workspace" change marker, as after a
/// registration): one stat per run, as every call did before the index had a header.
void BM_StatusTextFullScan(benchmark::State& state) {
  const fs::path& ws = workspace();
  for (auto _ : state) {
    state.PauseTiming();
    campaign::mark_changed(ws, campaign::whole_workspace);
    state.ResumeTiming();
    const std::string text = campaign::status_report(ws);
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["runs"] = run_count();
}

/// status_json(ws).dump(1): the nlohmann document (what `status --json` printed before).
void BM_StatusJson(benchmark::State& state) {
  const fs::path& ws = workspace();
  for (auto _ : state) {
    const std::string text = campaign::status_json(ws).dump(1);
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["runs"] = run_count();
}

/// `jamflow status --json` as it prints: the text written straight from the snapshot.
void BM_StatusJsonText(benchmark::State& state) {
  const fs::path& ws = workspace();
  for (auto _ : state) {
    const std::string text = campaign::status_json_report(ws);
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["runs"] = run_count();
}

}  // namespace

BENCHMARK(BM_StatusText)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->MinTime(2);
BENCHMARK(BM_StatusTextFullScan)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->MinTime(2);
BENCHMARK(BM_StatusJson)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->MinTime(2);
BENCHMARK(BM_StatusJsonText)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->MinTime(2);

BENCHMARK_MAIN();
