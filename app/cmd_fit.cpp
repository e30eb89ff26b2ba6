#include "commands.hpp"

namespace jamflow::app {

int cmd_fit(const FitOptions&) { return not_implemented("fit"); }

}  // namespace jamflow::app
