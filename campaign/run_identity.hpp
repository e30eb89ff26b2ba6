#pragma once
// Run identity (DESIGN.md §6): canonical JSON of the resolved parameters and its hash, plus the
// 12-significant-digit rounding that makes one point written two ways one run.

#include <string>

#include <nlohmann/json.hpp>

namespace jamflow::campaign {

/// x rounded to 12 significant digits (0.80 + 3*0.005 -> 0.815). Non-finite x unchanged.
double round12(double x);

/// Every floating-point number inside `j` rounded with round12; integers, strings untouched.
nlohmann::json round_numbers(const nlohmann::json& j);

/// Keys sorted, no whitespace, each number as the shortest string that round-trips.
std::string canonical_json(const nlohmann::json& j);

}  // namespace jamflow::campaign
