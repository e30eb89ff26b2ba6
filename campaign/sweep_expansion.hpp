#pragma once
// Expansion of a campaign's `sweep` node (docs/campaign-schema.md): product and zip of axes,
// each axis a list, a range or a log range, into the list of points (objects key -> value).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/problems.hpp"

namespace jamflow::campaign {

/// Values start + i·step, stop included when within 1e-9·step, each rounded to 12 digits.
/// Empty when step is zero or points away from stop.
std::vector<double> range_values(double start, double stop, double step);

/// `num` values geometrically spaced from start to stop (both included), rounded to 12 digits.
std::vector<double> logrange_values(double start, double stop, int num);

/// Points of a sweep node, in expansion order (the first item of a product varies slowest).
/// Problems go to `problems` (pointer relative to `pointer`); the axes met are appended to
/// `axes` (to reject an axis used twice and to check the continuation axis).
std::vector<nlohmann::json> expand_sweep(const nlohmann::json& node, const std::string& pointer,
                                         ProblemList& problems, std::vector<std::string>& axes);

/// Validates one parameter value on its own (type, range), adding a problem if it is bad.
/// Returns false on a problem.
bool check_parameter(const std::string& key, const nlohmann::json& value, const std::string& pointer,
                     ProblemList& problems);

/// True if `key` is a parameter a campaign may set; otherwise adds an "unknown key" problem.
bool check_parameter_key(const std::string& key, const nlohmann::json& value, const std::string& pointer,
                         ProblemList& problems);

}  // namespace jamflow::campaign
