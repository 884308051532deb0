#pragma once
// The plant-state snapshot the manager publishes for mhmctl and viewers.

#include <vector>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"

namespace mhm::manager_dds {

// Every agent of the plant: linear elements, carousel, players, matrix.
std::vector<core::AgentId> all_agents(const core::PlantConfig& cfg);

// Counters, agents out of service, and where the manager believes each disc is.
wire::PlantSnapshot make_snapshot(const core::Manager& manager, core::TimeUs now);

}  // namespace mhm::manager_dds
