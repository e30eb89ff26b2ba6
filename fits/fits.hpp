#pragma once
// The public surface of fits/: theory curves of the paper's section 2, GSL nonlinear
// least-squares models, the τ_c* scaling collapse and the regime crossover. fits works on
// tables and knows nothing of the engine.

#include <istream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamflow::fits {

/// A CSV table with a header row (the output of `jamflow table`). Cells kept as text;
/// numeric access parses them.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  static Table read_csv(std::istream& in);          ///< throws std::runtime_error
  static Table read_csv_file(const std::string& path);
  bool has(const std::string& column) const;
  std::vector<double> numbers(const std::string& column) const;  ///< throws if absent/non-numeric
  /// Rows where `column` equals `value` (numerically when both parse as numbers).
  Table where(const std::string& column, const std::string& value) const;
};

/// A fit that cannot give a number: too few points, non-convergence, singular Jacobian, bad
/// column or model name. The message says which.
struct FitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The subset of FitError that is bad input rather than a failed fit: unknown model or
/// column, bad window/fix value, non-numeric cell. `jamflow fit` exits 2 on it, 1 on any
/// other FitError. (Added by fits/; catching FitError still catches both.)
struct FitInputError : FitError {
  using FitError::FitError;
};

struct FitRequest {
  std::string model;  ///< P_d, eta_d, P_J, eta_J, power_law, collapse, P_J+eta_J, P_d+eta_d, crossover
  std::string x = "phi";
  std::string y;      ///< default per model (P_star for P_*, eta_star for eta_*)
  std::string err;    ///< default y + "_err"
  std::optional<std::pair<double, double>> window;  ///< unset = automatic window selection
  /// --fix k=v. "A/phi_max" = 2 (from --fix A=2*phi_max) ties P_d's A to 2·phi_max;
  /// "breakpoints" = n fixes the collapse's spline breakpoints.
  std::map<std::string, double> fixed;
  /// collapse: the τ_c* column; law models: points at several values of it are refused as
  /// mixed curves, unless it is the x column itself (a curve along τ_c*) or empty
  std::string tau_col = "tau_c";
  bool free_exponents = false;                      ///< collapse
};

/// The JSON of `jamflow fit` (DESIGN.md §6): each parameter {"value","err"}, plus chi2_dof,
/// n_points, window (and model-specific extras). Throws FitError.
nlohmann::json fit(const Table& table, const FitRequest& request);

/// The fitted curve sampled densely, as CSV text (x, y columns), for plots.
std::string plot_data_csv(const Table& table, const FitRequest& request,
                          const nlohmann::json& fit_result, int samples = 200);

/// One point of the τ_c* scaling collapse (added by fits/): x = (φ_J − φ)/τ_c*^{x_exponent},
/// y = y_data · τ_c*^{y_exponent} (P* τ_c*^{4/5} or η* τ_c*^{6/5}), its error scaled the same
/// way, and the fitted master curve at x.
struct CollapsedPoint {
  double phi = 0, tau_c = 0;
  double x = 0, y = 0, y_err = 0;
  double master = 0;
};

/// The collapsed points of a `collapse` fit: the points the fit used (its window, y > 0),
/// scaled with its phi_J and exponents. `fit_result` is what fit() returned for `request`.
/// Throws FitInputError when fit_result is not a collapse result.
std::vector<CollapsedPoint> collapsed_table(const Table& table, const FitRequest& request,
                                            const nlohmann::json& fit_result);

/// The same as CSV text: phi, tau_c, x, y, y_err, master.
std::string collapsed_table_csv(const Table& table, const FitRequest& request,
                                const nlohmann::json& fit_result);

}  // namespace jamflow::fits
