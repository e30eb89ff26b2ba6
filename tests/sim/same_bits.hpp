#pragma once
// Bit-for-bit comparison for the engine's bit-exactness tests (== would call 0.0 and -0.0 equal
// and NaN unequal to itself).

#include <cstring>
#include <span>
#include <vector>

namespace jamflow::sim::testing {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Equal lengths and equal bits (std::vector<double> or the state's ParticleArray).
inline bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace jamflow::sim::testing
