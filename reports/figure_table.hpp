#pragma once
// The tidy table behind one figure: one row per plotted point, measured or theoretical.
// Written as OUT/figures/<stem>.csv (for people and other tools) and <stem>.dat (the same
// points as gnuplot index blocks, one block per series, which the .gp script plots).

#include <optional>
#include <string>
#include <vector>

namespace jamflow::reports {

/// One plotted point. Measured points carry the run's parameters; theory rows carry only
/// the φ (and e) they were evaluated at. Missing values are empty cells in the CSV.
struct FigureRow {
  std::string panel;   ///< "a", "b" (the paper's panel letters)
  std::string kind;    ///< "data" | "theory" | "fit" | "paper" | "contour"
  std::string series;  ///< legend text, e.g. "tau_c*=0.000111" or "P_Q*"
  std::optional<double> N, e, tau_c, phi, seed;
  double x = 0;
  std::optional<double> x_err;
  double y = 0;
  std::optional<double> y_err;
  std::optional<double> size;  ///< particle diameter (snapshot rows only)
  std::string run_id;
};

struct FigureTable {
  std::vector<FigureRow> rows;

  /// The documented header (README.md, "What the report contains"): panel,kind,series,N,e,tau_c,phi,seed,
  /// x,x_err,y,y_err,size,run_id.
  static const std::vector<std::string>& columns();
  std::string to_csv() const;
  /// Series of one panel in first-appearance order.
  std::vector<std::string> series_of(const std::string& panel) const;
  /// gnuplot data: for each panel, for each series, one block "x y y_err x_err size" (0
  /// when absent) separated by two blank lines; block numbering in panel-then-series order.
  std::string to_gnuplot_data() const;
  /// Index of the block of (panel, series) in to_gnuplot_data(), or -1.
  int block_index(const std::string& panel, const std::string& series) const;
  bool has_kind(const std::string& panel, const std::string& kind) const;
};

}  // namespace jamflow::reports
