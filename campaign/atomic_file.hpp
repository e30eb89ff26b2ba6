#pragma once
// Part of campaign's public API (with campaign.hpp; listed as such in campaign/CMakeLists.txt):
// the one atomic writer of the project. Every file jamflow writes goes through here — the
// workspace, `jamflow sim --out`, `jamflow fit --out`, the reports — a temporary name in the
// same directory, fsync, rename, fsync of the directory, so a kill at any moment leaves the
// old or the new file (DESIGN.md §6).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace jamflow::campaign {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
/// The parent directory must exist: a vanished run directory is an error, not recreated.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// The whole file, or nullopt when it does not exist or cannot be read.
std::optional<std::string> read_file(const std::filesystem::path& path);

}  // namespace jamflow::campaign
