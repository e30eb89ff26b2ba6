#include <fmt/core.h>

#include <cstdio>

#include "commands.hpp"

namespace jamflow::app {

int not_implemented(const std::string& name) {
  fmt::print(stderr, "jamflow {}: not implemented yet\n", name);
  return 2;
}

}  // namespace jamflow::app
