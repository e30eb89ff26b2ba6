// Placeholder until fits land (issue 5): every entry point links and throws.
#include <stdexcept>

#include "fits/fits.hpp"

namespace jamflow::fits {
namespace {
[[noreturn]] void missing(const char* what) { throw std::logic_error(std::string("fits: not implemented yet: ") + what); }
}  // namespace
Table Table::read_csv(std::istream&) { missing("Table::read_csv"); }
Table Table::read_csv_file(const std::string&) { missing("Table::read_csv_file"); }
bool Table::has(const std::string&) const { missing("Table::has"); }
std::vector<double> Table::numbers(const std::string&) const { missing("Table::numbers"); }
Table Table::where(const std::string&, const std::string&) const { missing("Table::where"); }
nlohmann::json fit(const Table&, const FitRequest&) { missing("fit"); }
std::string plot_data_csv(const Table&, const FitRequest&, const nlohmann::json&, int) { missing("plot_data_csv"); }
}  // namespace jamflow::fits
