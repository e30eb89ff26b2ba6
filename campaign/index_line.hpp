#pragma once
// One line of WORKSPACE/index.jsonl, written with nlohmann::json and read back by a small
// parser for exactly that shape: `status` reads the whole index on every call, and a general
// JSON parse of 100 000 lines alone takes longer than status is allowed to.
//
// A line is a JSON array: [id, campaign, state, reason, engine, checkpoint,
// [summary_mtime_ns, result_size, failure_mtime_ns, params_size], label], where label is the
// array [N, phi, e, tau_c, dispersity, seed] of the run's parameters (null when unknown).

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "campaign/workspace_index.hpp"

namespace jamflow::campaign {

inline constexpr std::array<const char*, 6> label_keys = {"N", "phi", "e", "tau_c", "dispersity", "seed"};

std::string index_line(const IndexEntry& e);

/// The entry of one line, or nullopt when the line is not of that shape (it is then ignored:
/// the run is inspected again).
std::optional<IndexEntry> parse_index_line(std::string_view line);

/// The label array as text cells for a table: numbers with 6 significant digits, strings
/// unquoted, "-" for null.
std::array<std::string, 6> label_cells(const std::string& label);

}  // namespace jamflow::campaign
