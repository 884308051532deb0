#pragma once
// Simulated devices: the physical truth of the plant and the agents that act
// on it. They stand in for the hardware in mhm_sim (virtual time) and in the
// agent processes (real time, scaled). They know nothing of the manager: a
// command that is physically impossible is refused with a reason, so a planner
// bug shows up as a failed report, never passes silently.
//
// Time is the caller's business: begin() says how long the action takes
// (from the same TimingModel the planner uses), the caller waits that long
// (an event in mhm_sim, a timer in an agent) and then calls end(). Fault
// injection is a wrapper around any device (mhm/agents/faulty_device.hpp).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mhm/agents/device.hpp"
#include "mhm/core/config.hpp"

namespace mhm::sim {

using core::Action;
using core::AgentId;
using core::DiscId;
using core::TimeUs;

// The device seam is the agents' (mhm/agents/device.hpp); the simulated
// devices implement it.
using agents::Begun;
using agents::Device;
using agents::PhysicalPlant;

// Makes every device of a plant: linear elements, carousel, players, matrix.
std::vector<std::unique_ptr<Device>> make_devices(const core::PlantConfig& cfg);
// Makes one device (for an agent process).
std::unique_ptr<Device> make_device(AgentId id, const core::PlantConfig& cfg);

}  // namespace mhm::sim
