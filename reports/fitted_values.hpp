#pragma once
// The fitted-values table: φ_max(e), φ_J, every prefactor, the collapse exponents and φ_J
// from the collapse, the plateau exponents, each ± error beside the paper's value (DESIGN.md
// §3) with the deviation in units of our error.

#include <optional>
#include <string>
#include <vector>

#include "reports/fit_plan.hpp"

namespace jamflow::reports {

struct FittedValue {
  std::string quantity;  ///< e.g. "phi_max", "B (eta_d prefactor)"
  std::optional<double> e;
  std::string fit_key;   ///< key in fits.json
  std::optional<double> value, err;
  std::optional<double> paper;
  std::string missing;   ///< why there is no value (the fit's error)
  /// (value − paper)/err, when all three exist and err > 0.
  std::optional<double> deviation() const;
};

std::vector<FittedValue> fitted_values(const std::vector<FitRecord>& fits);

/// Markdown table (what reproduce-paper prints at the end and report.md shows).
std::string fitted_values_markdown(const std::vector<FittedValue>& values);
/// CSV: quantity,e,fit,value,err,paper,deviation_sigma,missing.
std::string fitted_values_csv(const std::vector<FittedValue>& values);

/// The note every comparison of η* prefactors carries.
extern const char* const kEtaNormalisationNote;

}  // namespace jamflow::reports
