#pragma once
// Failure detection: NaN/Inf in the state, an overlap beyond 0.3 σ_ij, or a temperature
// runaway end a run with a diagnostic instead of a silent garbage number.

#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/state.hpp"

namespace jamflow::sim {

inline constexpr double max_overlap_ratio = 0.3;
inline constexpr double max_temperature = 1.0;  ///< peculiar T in k σ0²: far beyond any sheared state here

struct Failure {
  long long step;
  int particle;  ///< original particle number, −1 when not about one particle
  std::string quantity;
  double value;
  nlohmann::json to_json() const {
    nlohmann::json v = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(std::to_string(value));
    return {{"step", step}, {"particle", particle}, {"quantity", quantity}, {"value", v}};
  }
};

/// Whether particles [begin, end) hold a non-finite position or velocity, as a carry bit (bit 63
/// of the result). A vectorisable pass: a double is NaN or ±Inf exactly when its exponent bits
/// are all ones, and then adding one unit of the exponent's lowest bit carries into bit 63
/// (and/add/or on 64-bit lanes, no branch, no compare). Exact in any order, so a thread team
/// can take it chunk by chunk (velocity_verlet_step's EndChecks).
inline std::uint64_t non_finite_carry(const State& s, int begin, int end) {
  constexpr std::uint64_t exponent = 0x7ff0000000000000ull, unit = 0x0010000000000000ull;
  std::uint64_t carry = 0;
  for (int k = 2 * begin; k < 2 * end; ++k) carry |= (std::bit_cast<std::uint64_t>(s.xy[k]) & exponent) + unit;
  for (const ParticleArray* v : {&s.vx, &s.vy})
    for (int k = begin; k < end; ++k) carry |= (std::bit_cast<std::uint64_t>((*v)[k]) & exponent) + unit;
  return carry & (1ull << 63);
}

/// The first particle with a non-finite position or velocity (the search runs only when a
/// carry says there is one).
inline std::optional<Failure> first_non_finite(const State& s, long long step) {
  for (int axis = 0; axis < 2; ++axis)
    for (int k = 0; k < s.N; ++k)
      if (const double v = s.xy[2 * k + axis]; !std::isfinite(v)) return Failure{step, s.id[k], axis ? "y" : "x", v};
  const std::pair<const char*, const ParticleArray*> arrays[] = {{"vx", &s.vx}, {"vy", &s.vy}};
  for (const auto& [name, v] : arrays)
    for (int k = 0; k < s.N; ++k)
      if (!std::isfinite((*v)[k])) return Failure{step, s.id[k], name, (*v)[k]};
  return std::nullopt;
}

inline std::optional<Failure> non_finite(const State& s, long long step) {
  if (!non_finite_carry(s, 0, s.N)) return std::nullopt;
  return first_non_finite(s, step);
}

}  // namespace jamflow::sim
