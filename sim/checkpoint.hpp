#pragma once
// Checkpoints (DESIGN.md §6): everything that determines future bits — positions, velocities
// and forces (the half kick of the next step needs them), the Lees–Edwards offset, the list
// pairs with their contact flags and drift accumulators, the sampler's series and counters,
// and the protocol clock. The preparation uses the RNG only before the first checkpoint.

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "sim/run_clock.hpp"
#include "sim/sampler.hpp"
#include "sim/state.hpp"

namespace jamflow::sim {

struct Checkpoint {
  State state;
  Sampler sampler;
  RunClock clock;
};

/// Rotation: the new checkpoint is written to a temporary name, checkpoint → prev, temporary
/// → checkpoint. A kill at any moment leaves a complete newest or previous checkpoint.
void save_checkpoint(const std::filesystem::path& path, const std::filesystem::path& prev,
                     const nlohmann::json& parameters, const Checkpoint& c);

/// The newest readable checkpoint (path, else prev), or nullopt when neither exists or is
/// readable. Throws std::runtime_error if a readable one belongs to other parameters.
std::optional<Checkpoint> load_checkpoint(const std::filesystem::path& path, const std::filesystem::path& prev,
                                          const nlohmann::json& parameters, const MeasureFlags& flags);

}  // namespace jamflow::sim
