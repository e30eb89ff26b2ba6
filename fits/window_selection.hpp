#pragma once
// Automatic fit windows: the −1 law holds away from φ_J and the OH law near it, so a model
// is fitted only where it holds. The rule: the largest contiguous window (most points) whose
// fit is acceptable, p(χ², dof) ≥ 0.01. For the −1 laws the window must start at the lowest
// density (they describe the approach from below); for the OH laws it must end at one of the
// four highest densities (it describes the approach to φ_J; up to three top points may be
// left out, e.g. a plateau at φ ≥ φ_J) and, among equally large ones, the highest wins.
// Without that anchor the OH law, with a far-away φ_J, can mimic the −1 law over the many
// low-density points and win on size.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace jamflow::fits {

enum class WindowAnchor {
  lowest,          ///< windows [x_0, x_j]
  highest,         ///< [x_i, x_j] with x_j among the 4 highest; ties go to higher densities
};

struct WindowChoice {
  double lo = 0, hi = 0;
  std::size_t candidates_tried = 0;
  std::string rule;  ///< human-readable description for the JSON
};

/// Minimum acceptable p-value of χ² for an automatic window.
inline constexpr double window_p_min = 0.01;

/// `xs`: the densities of all points (sorted). `try_fit(lo, hi)` fits the points in [lo, hi]
/// and returns the p-value of its χ², or nothing when the fit fails. Throws FitError when no
/// window of at least `min_points` points is acceptable.
WindowChoice choose_window(const std::vector<double>& xs, std::size_t min_points,
                           WindowAnchor anchor,
                           const std::function<std::optional<double>(double lo, double hi)>& try_fit);

}  // namespace jamflow::fits
