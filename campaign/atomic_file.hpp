#pragma once
// Every file jamflow writes goes through here: a temporary name in the same directory, fsync,
// rename, fsync of the directory, so a kill at any moment leaves the old or the new file.

#include <filesystem>
#include <optional>
#include <string>

namespace jamflow::campaign {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// The whole file, or nullopt when it does not exist or cannot be read.
std::optional<std::string> read_file(const std::filesystem::path& path);

}  // namespace jamflow::campaign
