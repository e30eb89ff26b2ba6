#include "commands.hpp"

namespace jamflow::app {

int cmd_report(const ReportOptions&) { return not_implemented("report"); }
int cmd_reproduce_paper(const ReproduceOptions&) { return not_implemented("reproduce-paper"); }

}  // namespace jamflow::app
