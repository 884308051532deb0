#pragma once
// Simulated devices: the physical truth of the plant and the agents that act
// on it. They stand in for the hardware in mhm_sim (virtual time) and in the
// agent processes (real time, scaled). They know nothing of the manager: a
// command that is physically impossible is refused with a reason, so a planner
// bug shows up as a failed report, never passes silently.
//
// Time is the caller's business: begin() says how long the action takes
// (from the same TimingModel the planner uses), the caller waits that long
// (an event in mhm_sim, a timer in an agent) and then calls end().

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/core/timing.hpp"
#include "mhm/core/types.hpp"

namespace mhm::sim {

using core::Action;
using core::AgentId;
using core::DiscId;
using core::TimeUs;

// What is physically where. Reuses the core's container bookkeeping, but it
// is a separate object: the devices' truth, which the manager only learns
// through reports.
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

enum class Fault : std::uint8_t {
  None,
  FailNext,   // the next action ends with a failed report
  HangNext,   // the next action never ends (no report)
  Jam,        // the device refuses every action from now on (holding what it holds)
};

struct Begun {
  bool ok{true};
  std::string reason;     // why it is refused
  TimeUs duration{0};     // how long until end() when ok
  bool hangs{false};      // ok but no end will ever come (fault injection)
};

// One agent's device. Small contract, after BehaviorTree's stateful node:
// begin() checks and starts, end() applies the effect.
class Device {
 public:
  virtual ~Device() = default;
  virtual AgentId id() const = 0;
  // Refuses an action not addressed to this device, of a kind it cannot do,
  // or physically impossible now; else returns its duration.
  virtual Begun begin(const Action& a, PhysicalPlant& plant) = 0;
  // The action's effect on the truth, at its end. Returns a failure reason if
  // the action fails at the end (an injected fault).
  virtual std::optional<std::string> end(const Action& a, PhysicalPlant& plant) = 0;
  bool busy() const { return busy_; }
  void inject(Fault f) { fault_ = f; }
  Fault fault() const { return fault_; }

 protected:
  bool busy_{false};
  Fault fault_{Fault::None};
};

// Makes every device of a plant: linear elements, carousel, players, matrix.
std::vector<std::unique_ptr<Device>> make_devices(const core::PlantConfig& cfg);
// Makes one device (for an agent process).
std::unique_ptr<Device> make_device(AgentId id, const core::PlantConfig& cfg);

}  // namespace mhm::sim
