#pragma once
// Every file of a report is written to a temporary name beside its destination and renamed
// into place (DESIGN.md §6): a kill at any moment leaves the old file or the new one, never
// half a file. A thin adapter over the project's one writer (campaign/atomic_file.hpp, public)
// that creates a figure tree's directories and throws on an unreadable file.

#include <filesystem>
#include <string_view>

namespace jamflow::reports {

/// Writes `content` to `path` atomically, creating parent directories. Throws
/// std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// The whole content of a file (binary-safe). Throws std::runtime_error if unreadable.
std::string read_file(const std::filesystem::path& path);

}  // namespace jamflow::reports
