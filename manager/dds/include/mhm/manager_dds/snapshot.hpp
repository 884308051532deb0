#pragma once
// The plant-state snapshot the manager publishes for mhmctl and viewers.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"

namespace mhm::manager_dds {

// Every agent of the plant: linear elements, carousel, players, matrix.
std::vector<core::AgentId> all_agents(const core::PlantConfig& cfg);

// Counters, agents out of service and why, where the manager believes each
// disc, gripper and player is, and the head of the queue. An agent for which
// `starting` gives a reason (wire::kNotYetSeen, wire::kNotYetInService) is
// out of service for it: the core takes an agent not yet heard for gone, but
// nothing was lost.
wire::PlantSnapshot make_snapshot(const core::Manager& manager, core::TimeUs now,
                                  const std::function<std::optional<std::string>(core::AgentId)>& starting = {});

}  // namespace mhm::manager_dds
