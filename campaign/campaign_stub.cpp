// Placeholder until campaigns land (issue 4): every entry point links and throws.
#include <stdexcept>

#include "campaign/campaign.hpp"

namespace jamflow::campaign {
namespace {
[[noreturn]] void missing(const char* what) { throw std::logic_error(std::string("campaign: not implemented yet: ") + what); }
}  // namespace
InputError::InputError(std::vector<Problem> p) : std::runtime_error("bad input"), problems(std::move(p)) {}
std::vector<Campaign> load_campaigns(const std::filesystem::path&) { missing("load_campaigns"); }
std::string run_id(const nlohmann::json&) { missing("run_id"); }
std::string to_string(RunState) { missing("to_string"); }
WorkspaceReader::WorkspaceReader(std::filesystem::path dir) : dir_(std::move(dir)) {}
std::vector<RunRecord> WorkspaceReader::runs() const { missing("WorkspaceReader::runs"); }
std::vector<std::string> WorkspaceReader::campaign_names() const { missing("campaign_names"); }
std::vector<std::string> WorkspaceReader::run_ids_of(const std::string&) const { missing("run_ids_of"); }
std::filesystem::path WorkspaceReader::run_dir(const std::string& id) const { return dir_ / "runs" / id; }
std::filesystem::path WorkspaceReader::result_file(const std::string& id) const { return run_dir(id) / "result.h5"; }
std::string table_csv(const WorkspaceReader&, const std::string&) { missing("table_csv"); }
int execute(const std::vector<Campaign>&, const std::filesystem::path&, const ExecuteOptions&) { missing("execute"); }
}  // namespace jamflow::campaign
