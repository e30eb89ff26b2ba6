// `jamflow status` on a synthetic workspace of 100 000 done runs (label "long"): the target is
// under 1 s once the index exists. The runs' files are hard links of one set of small files,
// so the workspace costs directories, not data.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>

#include "campaign/run_identity.hpp"
#include "campaign/sha256.hpp"
#include "sim/engine.hpp"
#include "support/command.hpp"
#include "test_support.hpp"

using namespace jamflow::testing;
namespace fs = std::filesystem;

namespace {

double seconds_of(const std::string& command) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_command(command);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(StatusSpeed, HundredThousandRunsUnderOneSecondWithIndex) {
  const int n = std::getenv("JAMFLOW_STATUS_RUNS") ? std::atoi(std::getenv("JAMFLOW_STATUS_RUNS")) : 100000;
  ScratchDir d;
  const fs::path ws = d / "ws";
  // ext4 allows 65 000 links per inode: a fresh set of prototype files every 50 000 runs.
  auto make_proto = [&](int k) {
    const fs::path proto = d / ("proto" + std::to_string(k));
    fs::create_directories(proto);
    const hid_t f = H5Fcreate((proto / "result.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    write_text(proto / "engine.json", nlohmann::json{{"engine_version", jamflow::sim::engine_version()}}.dump());
    write_text(proto / "summary.json", R"({"status": "done"})");
    write_text(proto / "params.json", jamflow::sim::parameters_to_json(jamflow::sim::Parameters{}).dump());
    return proto;
  };
  fs::path proto;
  nlohmann::json campaign = {{"name", "big"}, {"registered", 1.0}, {"runs", nlohmann::json::array()}};
  for (int i = 0; i < n; ++i) {
    if (i % 50000 == 0) proto = make_proto(i / 50000);
    const std::string id = jamflow::campaign::sha256_hex(std::to_string(i)).substr(0, 16);
    const fs::path dir = ws / "runs" / id;
    fs::create_directories(dir);
    for (const char* file : {"params.json", "engine.json", "summary.json", "result.h5"})
      fs::create_hard_link(proto / file, dir / file);
    campaign["runs"].push_back(id);
  }
  write_text(ws / "campaigns/big.json", campaign.dump());
  const std::string status = jamflow_command("status --workspace " + ws.string() + " >/dev/null");
  const double cold = seconds_of(status);  // scans every run and writes the index
  const double warm = seconds_of(status);
  const double json = seconds_of(jamflow_command("status --json --workspace " + ws.string() + " >/dev/null"));
  std::cerr << n << " runs: status without index " << cold << " s, with index " << warm << " s, --json " << json << " s\n";
  const auto st = nlohmann::json::parse(run_command(jamflow_command("status --json --workspace " + ws.string())).out);
  EXPECT_EQ(st["counts"]["done"], n);
  EXPECT_LT(warm, 1.0);
}
