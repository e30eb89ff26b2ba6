// Placeholder until reports land (issue 6).
#include <stdexcept>

#include "reports/report.hpp"

namespace jamflow::reports {
int write_report(const ReportOptions&) { throw std::logic_error("reports: not implemented yet"); }
}  // namespace jamflow::reports
