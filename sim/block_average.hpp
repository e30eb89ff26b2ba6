#pragma once
// Errors of correlated time series: Flyvbjerg–Petersen blocking for a mean, with a plateau
// test that says when the blocking curve has not converged (and then a conservative error),
// and a blocked jackknife for ratios of means (P* = ⟨P⟩/(n⟨T⟩) − 1 and friends, DESIGN.md §2).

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
  int level = 0;           ///< blocking level the error comes from: blocks of 2^level entries
  bool converged = true;   ///< the blocking curve reached a plateau (see blocking_error)
  double inflation = 1;    ///< err / (the plain blocking error at `level`), ≥ 1 when unconverged
};

/// Blocking parameters (Flyvbjerg & Petersen 1989; Lee et al., PRE 83, 066706 (2011)).
inline constexpr long long plateau_min_blocks = 32;  ///< blocks the optimal level must keep
inline constexpr long long plateau_err_blocks = 32;  ///< levels pooled into the converged error
inline constexpr long long plateau_check_blocks = 8; ///< levels that must not rise above it
inline constexpr long long fallback_min_blocks = 4;  ///< levels used when not converged

/// The plain mean of a series, summed in order (the mean blocking_error reports, to the bit).
double series_mean(const std::vector<double>& values);
/// Mean and blocking error. The series is blocked pairwise repeatedly; the optimal level is the
/// first whose block size B satisfies Lee et al.'s B³ > 2 n (err_B/err_1)⁴ and that still has
/// ≥ 32 blocks, and the curve must not rise significantly (3σ of each level's own uncertainty)
/// at the later levels with ≥ 8 blocks. Converged: the largest error among the levels from the
/// optimal one on with ≥ 32 blocks. Otherwise `converged` is false and the error is the largest,
/// over levels with ≥ 4 blocks, of that level's error corrected for the mean-subtraction bias
/// (block means correlated with the overall mean), see block_average.cpp.
MeanError blocking_error(const std::vector<double>& values);

/// f(means of the series) with a jackknife error over blocks of 2^level entries
/// (delete-one-block estimates; all series have the same length).
MeanError blocked_jackknife(const std::vector<const std::vector<double>*>& series, int level,
                            const std::function<double(const std::vector<double>&)>& f);

/// f(means) with its error: the level, plateau flag and inflation come from blocking_error of
/// the linearised series Σ_a ∂f/∂m_a (x_a − m_a) (the delta method); the error is the blocked
/// jackknife at that level times that inflation.
MeanError ratio_error(const std::vector<const std::vector<double>*>& series,
                      const std::function<double(const std::vector<double>&)>& f);

/// The series z_t = Σ_a ∂f/∂m_a (x_a,t − m_a) whose mean error is f(means)'s to first order (the
/// delta method; Wolff 2004, sec. 3.2), the gradient by central differences at the means.
std::vector<double> linearised(const std::vector<const std::vector<double>*>& series,
                               const std::function<double(const std::vector<double>&)>& f);

/// Integrated autocorrelation time in entries of the first n entries of `values` by Wolff's
/// Γ-method (Comput. Phys. Commun. 156, 143 (2004)): the autocorrelation Γ(t) summed up to the
/// automatic window W (the first W with exp(−W/τ(W)) − τ(W)/√(W m) < 0, eq. 52, S = 1.5), the
/// mean-subtraction bias removed to leading order (C(W) (1 + (2W + 1)/m), eq. 49), on the series
/// pooled into at most gamma_max_blocks equal blocks (the error of the mean is unchanged by the
/// pooling; it bounds the cost at O(512 W) per look). τ = ½ (err / naive err)² with the naive
/// error of the entries themselves (err² = 2 τ_int σ² / n for n ≫ τ_int). +inf when the window
/// never closes (W would exceed m/2: the series is too short for its correlations) or n < 2.
inline constexpr std::size_t gamma_max_blocks = 512;
double gamma_tau_int(const std::vector<double>& values, std::size_t n);

/// The adaptive stop (engine revision 5; Sampler::worst_relative_error, README "Adaptive stop
/// against a fixed strain"), in two parts: a series of n entries is resolved when each prefix of
/// k = n/2, 5n/8, …, n entries has k ≥ 256 (enough levels to see τ_int at all) and spans ≥ 30 of
/// its own Γ-method τ_int, and τ_int(n) ≤ 1.6 τ_int(n/2); then the prefix-averaged reported error
/// is compared with the target. Why 30, from AR(1) series run as the engine runs them
/// (tests/sim/test_adaptive_stop.cpp): no self-estimate of τ_int tells a series of 8 τ_int from
/// one of 16 (at 8 τ_int the smallest Γ span k/τ̂ of the prefixes is 10.7 in the median, 27 at its
/// 99th percentile; at 16 τ_int 14 and 32), so the span must sit in the tail of short series;
/// with 25, 9 of 200 series of ≤ 8 τ_int with errors far below any target passed, with 30 one.
/// Why the growth bound: while a series is shorter than its correlations its τ̂ grows ∝ n (the
/// span then stays near 10); once it resolves them τ̂ is flat within its noise. `tau(k)` is the
/// Γ-method τ_int of the first k entries (of the linearised series for a ratio).
inline constexpr long long stop_min_entries = 256;
inline constexpr double stop_min_span = 30;
inline constexpr double stop_max_tau_growth = 1.6;
bool spans_enough(double tau_int, std::size_t n);  ///< n ≥ 256 and n ≥ 30 τ_int (τ_int finite)
bool resolved(std::size_t n, const std::function<double(std::size_t)>& tau);

/// The relative error the stop compares with its target at n entries: the mean over the prefixes
/// of n/2, 5n/8, …, n entries of their reported relative error scaled to n entries, r(k) √(k/n);
/// +inf if any is not finite. One look at a noisy error estimate stops on its downward
/// fluctuations (optional stopping: over AR(1) realisations χ² = 1.6–1.7 at the first look below
/// target); the prefixes average the estimate over the last doubling of the series. Both parts
/// need only the stored series, so a resumed run stops where an uninterrupted one does.
double projected_relative_error(std::size_t n, const std::function<double(std::size_t)>& rel_err);

}  // namespace jamflow::sim
