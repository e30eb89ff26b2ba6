#pragma once
// Divergence laws y = c (φ_c − φ)^(−x): the "−1" laws P_d*, η_d* (eqs. Pd:eq, etad:eq,
// x = 1), the "OH" laws P_J*, η_J* (eqs. scaling:P, scaling:eta, x = 2 and 3), the free
// power law, and joint fits of several such branches sharing one critical density.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fits/least_squares.hpp"
#include "fits/series.hpp"

namespace jamflow::fits {

/// One data set following c (φ_c − φ)^(−exponent); with `tie`, c = tie · φ_c (the paper's
/// A = 2 φ_max) and c is not a free parameter.
struct Branch {
  Series data;
  std::string prefactor;   ///< parameter name of c ("A", "a", ...)
  double exponent = 1;
  std::optional<double> tie;
};

struct DivergenceSpec {
  std::string critical;    ///< "phi_max", "phi_J", "phi_c"
  std::vector<Branch> branches;
  bool free_exponent = false;  ///< single branch only; parameter "x"
};

struct DivergenceFit {
  std::vector<std::string> names;  ///< critical, untied prefactors, then x when free
  Solution solution;
  double value(const std::string& name) const;
  double error(const std::string& name) const;
};

/// c (φ_c − φ)^(−x).
double divergence(double phi, double phi_c, double c, double x);

/// Least-squares fit with φ_c > max φ of the data (reparametrised, least_squares.hpp) and
/// starting values from a scan of φ_c above the data, where each prefactor (and, for a free
/// exponent, x from ln y against ln(φ_c − φ)) is a linear fit. `fixed` holds parameters by
/// name. Throws FitInputError for an unknown or inadmissible fixed parameter, FitError when
/// the fit fails.
DivergenceFit fit_divergence(const DivergenceSpec& spec, const std::map<std::string, double>& fixed,
                             const SolveOptions& options = {});

}  // namespace jamflow::fits
