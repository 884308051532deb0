#pragma once
// The seam for real boards: a Device is the one thing a board's driver
// implements. The agent (agent_loop.hpp) owns one and never looks behind it;
// the simulated devices (sim/devices) implement it over the physical truth,
// and FaultyDevice (faulty_device.hpp) injects faults around any of them.
//
// The contract is BehaviorTree's stateful action node: begin() checks and
// starts an action (onStart), the caller waits the duration it returns, then
// end() applies its effect and says whether it failed (onRunning's last
// tick); halt() abandons it (onHalted). Time is the caller's: a board reports
// its own end through the agent's loop in the same way.

#include <optional>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/core/timing.hpp"
#include "mhm/core/types.hpp"

namespace mhm::agents {

// What is physically where, as one agent knows it: its own part is the truth
// (its device's), the rest mirrors its peers' reports. Reuses the core's
// container bookkeeping, but it is a separate object: the manager only learns
// it through reports.
struct PhysicalPlant {
  explicit PhysicalPlant(const core::PlantConfig& cfg)
      : config(cfg), timing(cfg), truth(core::PlantState::initial(cfg)) {}
  core::PlantConfig config;
  core::TimingModel timing;
  core::PlantState truth;
  // Grippers currently engaged with the carousel (a pick or place at its port):
  // the carousel refuses to rotate while any is.
  std::vector<bool> engaged_with_carousel = std::vector<bool>(static_cast<std::size_t>(config.columns), false);
  // The carousel is turning: no gripper may pick from or place into a slot.
  bool carousel_rotating{false};
};

struct Begun {
  bool ok{true};
  std::string reason;        // why it is refused
  core::TimeUs duration{0};  // how long until end() when ok
  bool hangs{false};         // ok but no end will ever come (fault injection)
};

class Device {
 public:
  virtual ~Device() = default;
  virtual core::AgentId id() const = 0;
  // Refuses an action not addressed to this device, of a kind it cannot do,
  // or physically impossible now; else starts it and returns its duration.
  virtual Begun begin(const core::Action& a, PhysicalPlant& plant) = 0;
  // The action's effect on the truth, at its end. Returns a failure reason if
  // the action failed.
  virtual std::optional<std::string> end(const core::Action& a, PhysicalPlant& plant) = 0;
  // Abandons the action begun: the device is free again and the truth is as
  // before it (a board stops where it is; a simulated one undoes nothing it
  // has not done).
  virtual void halt(const core::Action& a, PhysicalPlant& plant) = 0;
  virtual bool busy() const = 0;
};

}  // namespace mhm::agents
