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
  /// Integrated autocorrelation time in entries implied by err: ½ (err / naive err)², since
  /// err² = 2 τ_int σ² / n for n ≫ τ_int (the naive error σ / √n assumes independent entries).
  double tau_int = 0.5;
};

/// Blocking parameters (Flyvbjerg & Petersen 1989; Lee et al., PRE 83, 066706 (2011)).
inline constexpr long long plateau_min_blocks = 32;  ///< blocks the optimal level must keep
inline constexpr long long plateau_err_blocks = 32;  ///< levels pooled into the converged error
inline constexpr long long plateau_check_blocks = 8; ///< levels that must not rise above it
inline constexpr long long fallback_min_blocks = 4;  ///< levels used when not converged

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

/// The adaptive stop (Sampler::worst_relative_error, README "Adaptive stop against a fixed
/// strain"). An error is one to stop on when it converged, or when its series of n entries spans
/// ≥ 32 of its own τ_int estimates (the conservative error then has blocks of ≥ 8 τ_int at its
/// 4-block level), and n ≥ 256 (enough levels to see τ_int at all). A series of 2–8 τ_int can
/// look flat by chance: with 20 instead of 32, 2 % of AR(1) series of 2 τ_int passed at every
/// prefix below, with 32 none of 400 (tests/sim/test_adaptive_stop.cpp).
inline constexpr long long stop_min_entries = 256;
inline constexpr double stop_min_span = 32;
bool error_to_stop_on(const MeanError& m, std::size_t n);

/// The relative error the stop compares with its target at n entries: the mean over the prefixes
/// of n/2, 5n/8, …, n entries of their relative error scaled to n entries, r(k) √(k/n).
/// `rel(k)` is the relative error of the first k entries, +inf if it is not one to stop on. One
/// look at a noisy error estimate stops on its downward fluctuations (optional stopping: over
/// AR(1) realisations χ² = 1.6–1.7 at the first look below target); the prefixes average the
/// estimate over the last doubling of the series (χ² 0.9–1.1), and need only the series itself,
/// so a resumed run stops where an uninterrupted one does.
double projected_relative_error(std::size_t n, const std::function<double(std::size_t)>& rel);

}  // namespace jamflow::sim
