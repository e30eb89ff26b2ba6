// The commit in `jamflow --version` and in every run's engine record is taken when the build
// runs (cmake/write_version.cmake, run by the jamflow_version_header target at every build),
// not when the build was configured: here the script runs against a scratch git repository
// that gains a commit and then an uncommitted change, as a source tree does between builds.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/command.hpp"

using jamflow::testing::run_command;
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct ScratchRepo {
  fs::path dir = fs::temp_directory_path() / ("jamflow-version-" + std::to_string(::getpid()));
  fs::path header = dir / "out" / "version.hpp";
  ScratchRepo() {
    fs::remove_all(dir);
    fs::create_directories(dir / "cmake");
    fs::copy_file(fs::path(JAMFLOW_SOURCE_DIR) / "cmake" / "version.hpp.in", dir / "cmake" / "version.hpp.in");
  }
  ~ScratchRepo() { fs::remove_all(dir); }
  std::string git(const std::string& args) const {
    return run_command("git -C '" + dir.string() + "' -c user.name=test -c user.email=test@example.org " + args).out;
  }
  std::string head() const {
    std::string h = git("rev-parse --short=12 HEAD");
    while (!h.empty() && (h.back() == '\n' || h.back() == '\r')) h.pop_back();
    return h;
  }
  /// The build's step: the script as the jamflow_version_header target runs it.
  int stamp() const {
    return run_command("cmake -DSOURCE_DIR='" + dir.string() + "' -DOUTPUT='" + header.string() +
                       "' -DPROJECT_VERSION=9.8.7 -DCMAKE_BUILD_TYPE=Release -P '" +
                       (fs::path(JAMFLOW_SOURCE_DIR) / "cmake" / "write_version.cmake").string() + "'")
        .exit_code;
  }
};

}  // namespace

TEST(VersionStamp, NamesTheCommitOfEachBuildAndMarksUncommittedChanges) {
  if (run_command("git --version").exit_code != 0 || run_command("cmake --version").exit_code != 0)
    GTEST_SKIP() << "needs git and cmake";
  ScratchRepo repo;
  repo.git("init -q");
  std::ofstream(repo.dir / "a.txt") << "one\n";
  repo.git("add -A");
  repo.git("commit -q -m one");
  const std::string first = repo.head();
  ASSERT_EQ(first.size(), 12u);
  ASSERT_EQ(repo.stamp(), 0);
  std::string h = read_file(repo.header);
  EXPECT_NE(h.find("git_commit = \"" + first + "\""), std::string::npos) << h;
  EXPECT_NE(h.find("version = \"9.8.7\""), std::string::npos) << h;
  EXPECT_NE(h.find("build_type = \"Release\""), std::string::npos) << h;

  // Unchanged tree: the header is not rewritten (nothing recompiles).
  const auto written = fs::last_write_time(repo.header);
  ASSERT_EQ(repo.stamp(), 0);
  EXPECT_EQ(fs::last_write_time(repo.header), written);

  // A commit after the first build: the next build names it.
  std::ofstream(repo.dir / "a.txt") << "two\n";
  repo.git("commit -q -am two");
  const std::string second = repo.head();
  ASSERT_NE(second, first);
  ASSERT_EQ(repo.stamp(), 0);
  h = read_file(repo.header);
  EXPECT_NE(h.find("git_commit = \"" + second + "\""), std::string::npos) << h;

  // A tracked file changed and not committed: the commit is marked dirty.
  std::ofstream(repo.dir / "a.txt") << "three\n";
  ASSERT_EQ(repo.stamp(), 0);
  h = read_file(repo.header);
  EXPECT_NE(h.find("git_commit = \"" + second + "-dirty\""), std::string::npos) << h;
}

// The binary under test names the source tree's commit (the tree it was built from, in CI).
TEST(VersionStamp, JamflowVersionNamesTheSourceTreesCommit) {
  const auto r = run_command(std::string("git -C '") + JAMFLOW_SOURCE_DIR + "' rev-parse --short=12 HEAD");
  if (r.exit_code != 0) GTEST_SKIP() << "source tree is not a git checkout";
  const std::string head = r.out.substr(0, 12);
  const auto v = run_command(std::string(JAMFLOW_BINARY) + " --version");
  EXPECT_NE(v.out.find("commit " + head), std::string::npos) << v.out << " (HEAD " << head << ")";
}
