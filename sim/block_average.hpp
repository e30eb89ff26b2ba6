#pragma once
// Errors of correlated time series: Flyvbjerg–Petersen blocking for a mean, and a blocked
// jackknife for ratios of means (P* = ⟨P⟩/(n⟨T⟩) − 1 and friends, DESIGN.md §2).

#include <cstddef>
#include <functional>
#include <vector>

namespace jamflow::sim {

/// A sampled time series of bounded memory: once it holds `capacity` entries, neighbouring
/// entries are averaged pairwise (one blocking step) and later samples are pooled two by two.
/// Equal weights throughout, so means and blocking errors are unchanged by the pooling.
struct Series {
  std::vector<double> values;
  long long per_entry = 1;   ///< samples pooled in each entry
  double pending = 0;        ///< sum of the samples of the entry being filled
  long long pending_n = 0;
  static constexpr std::size_t capacity = 1 << 16;

  void add(double v);
  long long samples() const { return static_cast<long long>(values.size()) * per_entry + pending_n; }
};

struct MeanError {
  double mean = 0;
  double err = 0;
  int level = 0;  ///< blocking level used: blocks of 2^level entries
};

/// Mean and Flyvbjerg–Petersen error: the series is blocked pairwise repeatedly; the error
/// taken is the largest of the levels that still have at least 32 blocks (the plateau for a
/// converged run, conservative otherwise). Fewer than 32 entries: the naive error.
MeanError blocking_error(const std::vector<double>& values);

/// f(means of the series) with a jackknife error over blocks of 2^level entries
/// (delete-one-block estimates; all series have the same length).
MeanError blocked_jackknife(const std::vector<const std::vector<double>*>& series, int level,
                            const std::function<double(const std::vector<double>&)>& f);

}  // namespace jamflow::sim
