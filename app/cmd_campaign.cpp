#include "commands.hpp"

namespace jamflow::app {

int cmd_run(const RunOptions&) { return not_implemented("run"); }
int cmd_plan(const PlanOptions&) { return not_implemented("plan"); }
int cmd_status(const StatusOptions&) { return not_implemented("status"); }
int cmd_table(const TableOptions&) { return not_implemented("table"); }

}  // namespace jamflow::app
