#pragma once
// Per-run lock: flock(2) on runs/<id>/lock. The kernel drops a flock when its holder dies, so
// a lock left by a killed process is never mistaken for a live one (the "stale lock" case):
// whoever next tries the lock simply gets it. The lock file itself is never deleted, because
// deleting it would let two processes lock two different files of the same name.

#include <filesystem>
#include <optional>

namespace jamflow::campaign {

class RunLock {
 public:
  /// The exclusive lock, or nullopt when another live process holds it.
  static std::optional<RunLock> try_acquire(const std::filesystem::path& lock_file);
  RunLock(RunLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunLock& operator=(RunLock&&) = delete;
  RunLock(const RunLock&) = delete;
  ~RunLock();

 private:
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_;
};

/// True when a live process holds the lock (probed with a non-blocking shared lock).
bool is_locked(const std::filesystem::path& lock_file);

}  // namespace jamflow::campaign
