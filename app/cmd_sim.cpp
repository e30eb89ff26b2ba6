#include "commands.hpp"

namespace jamflow::app {

int cmd_sim(const SimOptions&) { return not_implemented("sim"); }

}  // namespace jamflow::app
