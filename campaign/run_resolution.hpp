#pragma once
// From a validated-on-the-fly campaign object to its runs: base ⊕ sweep point ⊕ replica seed,
// resolved by the engine (every key, defaults included), then overrides, then the
// continuation chain's predecessor ids, then the run id.

#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"
#include "campaign/problems.hpp"

namespace jamflow::campaign {

/// Runs of one campaign object (no `include`). Problems go to `problems`; the result is only
/// meaningful when none were added.
std::vector<RunSpec> resolve_runs(const nlohmann::json& campaign, ProblemList& problems);

/// `where` of an override (docs/campaign-schema.md): equality after 12-digit rounding, or a
/// {"min", "max"} range, inclusive.
bool matches_where(const nlohmann::json& resolved, const nlohmann::json& where);

/// Resolved parameters (sim::parameters_to_json of sim::parameters_from_json); throws
/// sim::ParameterError.
nlohmann::json resolve_parameters(const nlohmann::json& raw);

}  // namespace jamflow::campaign
