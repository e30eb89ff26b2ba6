#pragma once
// The `measure` names of DESIGN.md §2 and the flags the engine derives from a run's list:
// each flag switches on work (virial, contact tracking, profile, snapshots) only when asked.

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace jamflow::sim {

inline constexpr std::array<const char*, 6> measure_names = {"stress", "temperature", "contacts",
                                                             "collisions", "profile", "snapshots"};

struct MeasureFlags {
  bool stress = false, temperature = false, contacts = false, collisions = false, profile = false,
       snapshots = false;
  static MeasureFlags from(const std::vector<std::string>& list) {
    auto has = [&](const char* n) { return std::find(list.begin(), list.end(), n) != list.end(); };
    return {has("stress"), has("temperature"), has("contacts"), has("collisions"), has("profile"), has("snapshots")};
  }
};

}  // namespace jamflow::sim
