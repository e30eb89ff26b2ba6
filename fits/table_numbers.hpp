#pragma once
// Internal helpers of fits/ for reading numbers out of Table cells.

#include <optional>
#include <string>

namespace jamflow::fits {

/// The number in a cell, or nothing when it is empty or not a number.
std::optional<double> parse_number(const std::string& text);
/// Equality of table values after the campaign's 12-significant-digit rounding.
bool same_value(double a, double b);

}  // namespace jamflow::fits
