#pragma once
// The (x, y, σ) points a model is fitted to, read out of a Table.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fits/fits.hpp"

namespace jamflow::fits {

struct Series {
  std::vector<double> x, y, err;
  std::vector<std::size_t> rows;  ///< row of the table each point came from
  bool errors_given = true;       ///< false: no error column, unit weights
  std::size_t skipped = 0;        ///< rows without a y value (run did not measure it)
  std::size_t size() const { return x.size(); }
};

/// Points of columns x, y, err of `table`, sorted by x, restricted to the window when
/// given. Rows with an empty y (or err) cell are skipped; a missing column, a non-numeric
/// cell or a non-positive error is a FitInputError naming the column and row. An empty
/// `err` column name means y + "_err" when that column exists, else unit weights.
Series read_series(const Table& table, const std::string& x, const std::string& y,
                   const std::string& err,
                   const std::optional<std::pair<double, double>>& window = std::nullopt);

/// The points of `s` with x in [lo, hi].
Series restrict(const Series& s, double lo, double hi);

}  // namespace jamflow::fits
