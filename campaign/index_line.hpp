#pragma once
// One line of WORKSPACE/index.jsonl, written with nlohmann::json and read back by a small
// parser for exactly that shape: `status` reads the whole index on every call, and a general
// JSON parse of 100 000 lines alone takes longer than status is allowed to.
//
// The first line is a header object (IndexHeader): what the index was checked against when
// written. Every other line is a JSON array: [id, campaign, state, reason, engine, checkpoint,
// [summary_mtime_ns, result_size, failure_mtime_ns, params_size], label], where label is the
// array [N, phi, e, tau_c, dispersity, seed] of the run's parameters (null when unknown).
// An index without the header (older jamflow) is still read; it is just never "fresh".

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "campaign/workspace_index.hpp"

namespace jamflow::campaign {

inline constexpr std::array<const char*, 6> label_keys = {"N", "phi", "e", "tau_c", "dispersity", "seed"};

std::string index_line(const IndexEntry& e);

/// What the index was written against: the engine, and the modification times of runs/ and
/// campaigns/ observed before the scan began. While all three are unchanged and no change
/// marker (index_changes.hpp) is pending, `status` trusts the index without a stat per run.
struct IndexHeader {
  std::string engine;
  std::int64_t runs_mtime_ns = -1;
  std::int64_t campaigns_mtime_ns = -1;
  bool operator==(const IndexHeader&) const = default;
};
std::string index_header_line(const IndexHeader& h);
std::optional<IndexHeader> parse_index_header(std::string_view line);

/// One line as views into the index text, for reading 100 000 lines without building an
/// entry (and its strings) per run. `escaped`: reason or campaign hold JSON escapes, so their
/// views are not the text; parse_index_line gives the text then.
struct IndexLineView {
  std::string_view id, campaign, reason, engine, label;
  RunState state = RunState::planned;
  bool has_checkpoint = false;
  bool escaped = false;
  bool engine_escaped = false;
  FileStamp stamp;
};
std::optional<IndexLineView> parse_index_view(std::string_view line);

/// The entry of one line, or nullopt when the line is not of that shape (it is then ignored:
/// the run is inspected again).
std::optional<IndexEntry> parse_index_line(std::string_view line);

/// Calls visit(k, token) for the elements of a label array in order: token is the element's
/// JSON text (a number, a quoted string with its escapes, or null). Stops at the end of the
/// array, at anything malformed, or after the six keys. One reader for the table cells and the
/// JSON of `status --json`, on the same cursor as the line's.
void for_each_label_element(std::string_view label, const std::function<void(std::size_t, std::string_view)>& visit);

/// The label array as text cells for a table: numbers with 6 significant digits, strings
/// unquoted, "-" for null. The second form reuses the cells' storage (one call per row).
std::array<std::string, 6> label_cells(const std::string& label);
void label_cells(std::string_view label, std::array<std::string, 6>& cells);

}  // namespace jamflow::campaign
