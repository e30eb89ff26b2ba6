#pragma once
// result.h5 (DESIGN.md §6): parameters and summary as JSON string attributes, the sampled
// time series, the final state (usable as a continuation start), profile and snapshots.

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/sampler.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

struct FinalState {
  double L = 0, offset = 0, gamma_dot = 0;
  std::vector<double> x, y, vx, vy, diameter;  ///< original particle order
};

void write_result(const std::filesystem::path& path, const nlohmann::json& parameters, const nlohmann::json& summary,
                  const State& s, const Sampler& sampler, double sample_interval);

FinalState read_final_state(const std::filesystem::path& path);

}  // namespace jamflow::sim
