// The study driver (bench/study/study, issue 7 "Run time against error") at its small scale:
// 112 runs of every group, a few seconds on two cores. What is checked is what the README's
// study tables rest on: every group × state point has its rows, each group's reference cell is
// where its bias is measured from, the Pareto front is exactly the set of points no other point
// beats in both cost and error, and an interrupted study continues without losing or repeating a
// run (runs.csv is its record: a re-run reads it and computes only what is missing).

#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Row = std::map<std::string, std::string>;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

std::vector<Row> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const auto f = split(line);
    Row r;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) r[header[k]] = f[k];
    rows.push_back(r);
  }
  return rows;
}

int run_study(const fs::path& out, const std::string& extra = "") {
  const std::string cmd = std::string(JAMFLOW_STUDY_BINARY) + " --scale small --jobs 2 --out " + out.string() + " " +
                          extra + " > " + (out / "log.txt").string() + " 2>&1";
  return std::system(cmd.c_str());
}

/// One study at small scale, shared by the tests (its runs are the expensive part): CTest's
/// fixture setup runs it into JAMFLOW_STUDY_DIR once for all cases; run outside CTest, the first
/// case that finds no tables runs it there.
class StudySmall : public ::testing::Test {
 protected:
  static fs::path dir;
  static int status;
  static void SetUpTestSuite() {
    dir = JAMFLOW_STUDY_DIR;
    status = 0;
    if (!fs::exists(dir / "knobs.csv")) {
      fs::create_directories(dir);
      status = run_study(dir);
    }
  }
  void SetUp() override { ASSERT_EQ(status, 0) << read_text(dir / "log.txt"); }
};
fs::path StudySmall::dir;
int StudySmall::status = -1;

std::size_t data_lines(const std::string& csv) {
  std::size_t n = 0;
  for (char c : csv) n += c == '\n';
  return n - 1;  // the header
}

}  // namespace

TEST_F(StudySmall, EveryGroupAndStatePointHasItsRows) {
  const auto knobs = read_csv(dir / "knobs.csv");
  std::map<std::string, std::set<std::string>> states_of;
  for (const auto& r : knobs) states_of[r.at("group")].insert(r.at("state"));
  const std::set<std::string> all = {"mono_phi0.50_e0.99", "bi_phi0.80_e0.9", "bi_phi0.84_e0.9"};
  for (const char* g : {"dt", "dt_discrete", "N", "transient", "sampling", "skin", "adaptive", "adaptive_fixed"})
    EXPECT_EQ(states_of[g], all) << g;
  // The groups the plan runs at one or two state points only (the small scale's choice).
  EXPECT_EQ(states_of["threads"], std::set<std::string>{"bi_phi0.80_e0.9"});
  EXPECT_EQ(states_of["stiff_dt"], std::set<std::string>{"bi_phi0.80_e0.9"});
  EXPECT_EQ(states_of["windows"], std::set<std::string>{"mono_phi0.50_e0.99"});
  // Every run of the plan is recorded once, done.
  const auto runs = read_csv(dir / "runs.csv");
  EXPECT_EQ(runs.size(), 112u);
  std::set<std::string> keys;
  for (const auto& r : runs) {
    EXPECT_TRUE(keys.insert(r.at("key")).second) << "recorded twice: " << r.at("key");
    EXPECT_EQ(r.at("status"), "done") << r.at("key");
  }
}

TEST_F(StudySmall, EachGroupMeasuresItsBiasFromOneReferenceCell) {
  // Groups with a reference of their own (dt at 0.02, N at its largest, …): per state point and
  // observable exactly one value has bias 0 ± 0, and it is the group's reference. Groups judged
  // against another group's reference (dt_discrete against dt at 0.02, adaptive against
  // adaptive_fixed) have none.
  const auto knobs = read_csv(dir / "knobs.csv");
  const std::map<std::string, double> reference = {{"dt", 0.02}, {"N", 512},      {"transient", 0.5},
                                                   {"sampling", 1.0}, {"skin", 0.2}, {"threads", 1},
                                                   {"stiff_dt", 0.02}, {"adaptive_fixed", 2.0}};
  std::map<std::string, int> zeros;
  for (const auto& r : knobs) {
    const bool zero = std::stod(r.at("rel_bias")) == 0 && std::stod(r.at("rel_bias_err")) == 0;
    const std::string g = r.at("group");
    if (g == "dt_discrete" || g == "adaptive") {
      EXPECT_FALSE(zero) << g << " " << r.at("state") << " " << r.at("value");
      continue;
    }
    if (!zero) continue;
    ++zeros[g + " " + r.at("state") + " " + r.at("obs")];
    if (reference.count(g)) {
      EXPECT_DOUBLE_EQ(std::stod(r.at("value")), reference.at(g)) << g << " " << r.at("state");
    }
  }
  for (const auto& [cell, n] : zeros) EXPECT_EQ(n, 1) << cell;
  // 3 observables × (6 groups with a reference of their own at 3 state points + threads,
  // stiff_dt and windows at one each).
  EXPECT_EQ(zeros.size(), 3u * (6 * 3 + 3));
}

TEST_F(StudySmall, TheParetoFrontIsExactlyTheNonDominatedPoints) {
  // Recomputed here from the same points: a point is on the front when no other point of its
  // state and observable costs no more CPU and has a smaller error.
  const auto points = read_csv(dir / "pareto.csv");
  ASSERT_GT(points.size(), 100u);
  int on_front = 0;
  for (const auto& p : points) {
    bool dominated = false;
    for (const auto& o : points)
      if (&o != &p && o.at("state") == p.at("state") && o.at("obs") == p.at("obs") &&
          std::stod(o.at("cpu_s")) <= std::stod(p.at("cpu_s")) &&
          std::stod(o.at("rel_total_truth")) < std::stod(p.at("rel_total_truth")))
        dominated = true;
    EXPECT_EQ(p.at("on_front"), dominated ? "0" : "1") << p.at("state") << " " << p.at("obs") << " " << p.at("group")
                                                      << " " << p.at("value");
    on_front += !dominated;
  }
  // Each of the 9 (state, observable) panels has a front, and not every point is on it.
  EXPECT_GE(on_front, 9);
  EXPECT_LT(on_front, static_cast<int>(points.size()) / 2);
}

TEST_F(StudySmall, ARerunComputesNothingAndWritesTheSameTables) {
  const std::string runs = read_text(dir / "runs.csv"), knobs = read_text(dir / "knobs.csv"),
                    pareto = read_text(dir / "pareto.csv"), tables = read_text(dir / "tables.md");
  ASSERT_EQ(run_study(dir), 0) << read_text(dir / "log.txt");
  // (Compared as booleans: the files are tens of kB.)
  EXPECT_TRUE(read_text(dir / "runs.csv") == runs) << "a re-run computed again what was recorded";
  EXPECT_TRUE(read_text(dir / "knobs.csv") == knobs);
  EXPECT_TRUE(read_text(dir / "pareto.csv") == pareto);
  EXPECT_TRUE(read_text(dir / "tables.md") == tables);
}

TEST_F(StudySmall, AStudyKilledWhileWritingARunLosesOnlyThatRunAndRecordsItOnce) {
  // A kill in the middle of appending a line leaves runs.csv ending in a cut line. The next
  // study must run that job once more and record it on a line of its own: then a third study
  // finds everything and computes nothing.
  const fs::path cut = dir / "cut";
  fs::remove_all(cut);
  fs::create_directories(cut);
  std::string runs = read_text(dir / "runs.csv");
  ASSERT_EQ(runs.back(), '\n');
  const std::size_t last = runs.rfind('\n', runs.size() - 2) + 1;  // start of the last line
  const std::string last_line = runs.substr(last);
  const std::string last_key = last_line.substr(0, last_line.find(','));
  {
    std::ofstream out(cut / "runs.csv", std::ios::binary);
    out << runs.substr(0, last + last_line.size() / 2);  // the last line cut in its middle
  }
  ASSERT_EQ(run_study(cut), 0) << read_text(cut / "log.txt");
  const std::string log = read_text(cut / "log.txt");
  EXPECT_NE(log.find(last_key), std::string::npos) << "the cut run was not run again:\n" << log;
  EXPECT_NE(log.find("[100%] " + last_key), std::string::npos) << "more than the cut run was run again:\n" << log;
  const std::string after = read_text(cut / "runs.csv");
  ASSERT_EQ(run_study(cut), 0) << read_text(cut / "log.txt");
  EXPECT_TRUE(read_text(cut / "runs.csv") == after) << "the re-run job was not recorded where a study can read it";
  std::size_t recorded = 0;
  for (const auto& r : read_csv(cut / "runs.csv")) recorded += r.at("key") == last_key && r.count("unconverged");
  EXPECT_EQ(recorded, 1u);
  EXPECT_EQ(data_lines(after), data_lines(runs) + 1);  // the cut line stays, unread; one new line
}
