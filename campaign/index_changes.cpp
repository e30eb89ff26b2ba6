#include "campaign/index_changes.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <random>

#include <fmt/format.h>

#include "campaign/workspace_layout.hpp"

namespace jamflow::campaign {

void mark_changed(const std::filesystem::path& ws, std::string_view what) noexcept {
  try {
    static thread_local std::mt19937_64 rng{std::random_device{}()};
    // Not a workspace (a worker given a wrong --workspace): nothing is cached, nothing to mark,
    // and no directory is created there.
    if (!std::filesystem::is_directory(layout::runs_dir(ws))) return;
    const auto dir = layout::index_changes_dir(ws);
    std::error_code ec;
    std::filesystem::create_directory(dir, ec);
    const auto name = dir / fmt::format("{}.{}.{:016x}", what, ::getpid(), rng());
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      // Durable like the run files it announces: after a power loss a lost marker would
      // leave a cached "failed" over a run that was cleared for its retry.
      if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
      }
      return;
    }
  } catch (...) {
  }
  ::unlink(layout::index_file(ws).c_str());
}

PendingChanges pending_changes(const std::filesystem::path& ws) {
  PendingChanges p;
  DIR* d = ::opendir(layout::index_changes_dir(ws).c_str());
  if (!d) return p;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name = e->d_name;
    if (name.empty() || name[0] == '.') continue;  // ".", "..", and nothing of ours
    const std::string_view what = name.substr(0, name.find('.'));
    if (what == whole_workspace) p.workspace = true;
    else p.runs.emplace(what);
    p.markers.emplace_back(name);
  }
  ::closedir(d);
  return p;
}

void clear_changes(const std::filesystem::path& ws, const std::vector<std::string>& markers) {
  const auto dir = layout::index_changes_dir(ws);
  for (const auto& m : markers) ::unlink((dir / m).c_str());
}

}  // namespace jamflow::campaign
