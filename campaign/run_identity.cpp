// Canonical JSON and run ids. nlohmann::json keeps object keys in a std::map (sorted) and
// prints doubles as the shortest string that round-trips, which is exactly the canonical form
// DESIGN.md §6 asks for; the hash is SHA-256 (sha256.cpp).
#include "campaign/run_identity.hpp"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/sha256.hpp"

namespace jamflow::campaign {

double round12(double x) {
  if (!std::isfinite(x) || x == 0.0) return x;
  // Printing with 12 significant digits and reading back is the rounding itself, done by the
  // same decimal conversion that produced the user's spelling.
  const std::string s = fmt::format("{:.11e}", x);
  return std::strtod(s.c_str(), nullptr);
}

nlohmann::json round_numbers(const nlohmann::json& j) {
  if (j.is_number_float()) return round12(j.get<double>());
  if (j.is_array() || j.is_object()) {
    nlohmann::json out = j;
    for (auto& v : out) v = round_numbers(v);
    return out;
  }
  return j;
}

std::string canonical_json(const nlohmann::json& j) {
  // -0.0 and 0.0 are the same parameter value; print both as 0.
  if (j.is_number_float() && j.get<double>() == 0.0) return "0.0";
  if (j.is_object()) {
    std::string out = "{";
    bool first = true;
    for (const auto& [k, v] : j.items()) {
      if (!first) out += ',';
      first = false;
      out += nlohmann::json(k).dump();
      out += ':';
      out += canonical_json(v);
    }
    return out + "}";
  }
  if (j.is_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ',';
      out += canonical_json(j[i]);
    }
    return out + "]";
  }
  return j.dump();
}

std::string run_id(const nlohmann::json& resolved_params) {
  return sha256_hex(canonical_json(resolved_params)).substr(0, 16);
}

}  // namespace jamflow::campaign
