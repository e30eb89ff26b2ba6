// Placeholder until reports land (issue 6).
#include "reports/report.hpp"
