// Scan of candidate windows, largest first, so a data set that the model describes
// throughout costs one fit.
#include "fits/window_selection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>

#include "fits/fits.hpp"

namespace jamflow::fits {

WindowChoice choose_window(const std::vector<double>& xs, std::size_t min_points,
                           WindowAnchor anchor,
                           const std::function<std::optional<double>(double, double)>& try_fit) {
  std::vector<double> u = xs;
  std::sort(u.begin(), u.end());
  u.erase(std::unique(u.begin(), u.end()), u.end());
  auto count = [&](double lo, double hi) {
    return static_cast<std::size_t>(std::count_if(xs.begin(), xs.end(),
                                                  [&](double x) { return x >= lo && x <= hi; }));
  };
  // Candidates (points, i, j), most points first; ties by the anchor's preference.
  std::vector<std::tuple<std::size_t, std::size_t, std::size_t>> cands;
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (anchor == WindowAnchor::lowest && i > 0) break;
    const std::size_t j0 = anchor == WindowAnchor::highest && u.size() > 4 ? u.size() - 4 : i;
    for (std::size_t j = std::max(i, j0); j < u.size(); ++j) {
      const std::size_t n = count(u[i], u[j]);
      if (n >= min_points) cands.emplace_back(n, i, j);
    }
  }
  std::sort(cands.begin(), cands.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::get<2>(a) > std::get<2>(b);  // higher upper end first
  });
  WindowChoice best;
  bool found = false;
  double best_p = -1;
  std::size_t best_n = 0;
  for (const auto& [n, i, j] : cands) {
    if (found && n < best_n) break;  // only equally large windows can still compete
    ++best.candidates_tried;
    const auto p = try_fit(u[i], u[j]);
    if (!p || *p < window_p_min) continue;
    // Among equally large windows: the highest for the OH laws (sorted first), so only a
    // strictly better p-value from the same end would replace it — keep the first.
    if (!found || (anchor == WindowAnchor::lowest && *p > best_p)) {
      best.lo = u[i], best.hi = u[j], best_p = *p, best_n = n;
      found = true;
    }
  }
  if (!found)
    throw FitError(fmt::format("no automatic window of at least {} points has an acceptable fit "
                               "(p(chi2) >= {}; {} windows tried): give --window lo:hi",
                               min_points, window_p_min, best.candidates_tried));
  best.rule = fmt::format(
      "automatic: the largest window {} with p(chi2) >= {} ({} windows tried)",
      anchor == WindowAnchor::lowest ? "starting at the lowest density"
                                     : "ending at one of the 4 highest densities",
      window_p_min, best.candidates_tried);
  return best;
}

}  // namespace jamflow::fits
