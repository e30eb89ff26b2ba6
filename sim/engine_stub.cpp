// Placeholder until the engine lands (issue 3): every entry point links and throws, so the
// folders that consume sim/ can be built and tested against the header meanwhile.
#include <stdexcept>

#include "sim/engine.hpp"

namespace jamflow::sim {
namespace {
[[noreturn]] void missing(const char* what) { throw std::logic_error(std::string("sim: not implemented yet: ") + what); }
}  // namespace
const std::vector<std::string>& parameter_keys() { missing("parameter_keys"); }
Parameters parameters_from_json(const nlohmann::json&, const Parameters&) { missing("parameters_from_json"); }
nlohmann::json parameters_to_json(const Parameters&) { missing("parameters_to_json"); }
Derived derive(const Parameters&) { missing("derive"); }
std::string engine_version() { missing("engine_version"); }
RunOutcome run(const Parameters&, const RunOptions&) { missing("run"); }
ResultData read_result(const std::filesystem::path&) { missing("read_result"); }
}  // namespace jamflow::sim
