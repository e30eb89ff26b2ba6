#pragma once
// Regime classification (section 3.4, figure phase): for each restitution e, the density
// φ_×(e) where the data leave the "−1" law c/(φ_max − φ) (eqs. Pd:eq, etad:eq) and follow the
// "OH" law c (φ_J − φ)^(−2) for P* or ^(−3) for η* (eqs. scaling:P, scaling:eta).
//
// Method: split the points (sorted by φ) in two; fit the −1 law to the lower part and the OH
// law to the upper part (each with its own free critical density and prefactor, at least
// three points each); the split with the smallest total χ² wins, and φ_× is where the two
// fitted curves cross between the last −1 point and the first OH point, the interval widened
// by one gap width on each side (where they are closest when they do not cross there).
// Uncertainty: a parametric bootstrap, each replica drawing every y from a normal
// distribution with the data's error bar, repeating the
// split search; err = standard deviation of φ_× over the replicas. With a tau_omega_star
// column, τ_ω* at φ_× is interpolated (ln τ_ω* linear in φ) and bootstrapped the same way —
// the paper's criterion says it is ≈ 0.01.

#include <string>

#include <nlohmann/json.hpp>

#include "fits/fits.hpp"

namespace jamflow::fits {

/// Replicas of the bootstrap (fixed gsl_rng seed: results are reproducible).
inline constexpr int crossover_bootstrap_replicas = 200;

nlohmann::json fit_crossover(const Table& table, const FitRequest& request);

/// Both fitted laws per e, sampled densely: columns e, <x>, minus1, OH (a cell is empty
/// outside the part of the data its law was fitted to).
std::string crossover_plot_csv(const Table& table, const FitRequest& request,
                               const nlohmann::json& fit_result, int samples);

}  // namespace jamflow::fits
