#pragma once
// The named divergence-law models of `jamflow fit` (DESIGN.md §6): P_d, eta_d, P_J, eta_J,
// power_law and the joint P_J+eta_J, P_d+eta_d.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fits/fits.hpp"
#include "fits/window_selection.hpp"

namespace jamflow::fits {

struct LawBranch {
  std::string y;          ///< default y column
  std::string prefactor;  ///< parameter name
  double exponent;
};

struct LawModel {
  std::string name;
  std::string critical;   ///< phi_max, phi_J, phi_c
  std::vector<LawBranch> branches;
  bool free_exponent = false;
  WindowAnchor anchor = WindowAnchor::highest;
};

/// The model called `name`, or nothing.
std::optional<LawModel> law_model(const std::string& name);

/// Fits a law model (explicit or automatic window) and returns the JSON of `jamflow fit`.
nlohmann::json fit_law(const Table& table, const FitRequest& request, const LawModel& model);

/// CSV of the fitted law(s) sampled over the fit window: x, then one column per branch.
std::string law_plot_csv(const LawModel& model, const nlohmann::json& fit_result, int samples);

}  // namespace jamflow::fits
