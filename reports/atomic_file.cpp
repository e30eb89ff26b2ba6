#include "reports/atomic_file.hpp"

#include <fmt/core.h>

#include <stdexcept>
#include <string>

#include "campaign/atomic_file.hpp"

namespace jamflow::reports {

// One atomic writer for the whole project (campaign/atomic_file.hpp, public: temporary, fsync,
// rename, fsync of the directory); reports only add the parent directories a figure tree
// needs, and an unreadable input is an error here, not an absent value.
void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  campaign::write_file_atomic(path, content);
}

std::string read_file(const std::filesystem::path& path) {
  if (auto text = campaign::read_file(path)) return *std::move(text);
  throw std::runtime_error(fmt::format("cannot read {}", path.string()));
}

}  // namespace jamflow::reports
