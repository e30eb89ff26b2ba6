#pragma once
// The theory curves a figure draws, evaluated through fits/theory.hpp (the one home of the
// paper's section-2 formulas): this file only names them and samples them over φ.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jamflow::reports {

/// Parameters of the scaling forms: phi_max, A, B (P_d, eta_d), phi_J, a, b (P_J, eta_J).
using CurveParams = std::map<std::string, double>;

/// Value of curve `name` (figure_catalog.hpp lists the names) at φ, or nullopt outside its
/// domain (beyond a divergence, or a parameter it needs is absent).
std::optional<double> theory_value(const std::string& name, double phi, double e,
                                   const CurveParams& params);

/// Legend text of a curve, e.g. "P_Q*" or "P_d* (phi_max=0.841, A=1.682)".
std::string curve_label(const std::string& name, const CurveParams& params, double e);

/// `samples` evenly spaced φ in [lo, hi].
std::vector<double> phi_samples(double lo, double hi, int samples = 120);

}  // namespace jamflow::reports
