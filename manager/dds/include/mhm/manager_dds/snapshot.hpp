#pragma once
// The plant-state snapshot the manager publishes for mhmctl and viewers.

#include <functional>
#include <vector>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"

namespace mhm::manager_dds {

// Every agent of the plant: linear elements, carousel, players, matrix.
std::vector<core::AgentId> all_agents(const core::PlantConfig& cfg);

// Counters, agents out of service and why, where the manager believes each
// disc, gripper and player is, and the head of the queue. An agent for which
// `never_seen` holds is out of service as "not yet seen": the core takes it
// for gone, but nothing was lost.
wire::PlantSnapshot make_snapshot(const core::Manager& manager, core::TimeUs now,
                                  const std::function<bool(core::AgentId)>& never_seen = {});

}  // namespace mhm::manager_dds
