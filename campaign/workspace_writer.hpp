#pragma once
// Recording campaigns in a workspace: campaigns/<name>.json and runs/<id>/params.json for
// every run not yet present. The only place (with the worker) that creates workspace files.

#include <filesystem>
#include <vector>

#include "campaign/campaign.hpp"

namespace jamflow::campaign {

/// Creates the workspace layout and registers the campaigns and their runs. A run already
/// present keeps its files; its params.json must equal the expansion's (else InputError).
void register_campaigns(const std::vector<Campaign>& campaigns, const std::filesystem::path& ws);

}  // namespace jamflow::campaign
