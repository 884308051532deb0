#pragma once
// Fault injection around any Device: the tests' and the operator's way to
// make an agent fail, hang or jam (mhm_<agent> --inject, SIGUSR1/SIGUSR2).

#include <memory>

#include "mhm/agents/device.hpp"

namespace mhm::agents {

enum class Fault : std::uint8_t {
  None,
  FailNext,  // the next action ends with a failed report, without effect
  HangNext,  // the next action never ends (no report); the device is free again
  Jam,       // every action is refused from now on (holding what it holds)
};

const char* to_string(Fault f);

class FaultyDevice final : public Device {
 public:
  explicit FaultyDevice(std::unique_ptr<Device> inner) : inner_(std::move(inner)) {}
  core::AgentId id() const override { return inner_->id(); }
  Begun begin(const core::Action& a, PhysicalPlant& plant) override;
  std::optional<std::string> end(const core::Action& a, PhysicalPlant& plant) override;
  void halt(const core::Action& a, PhysicalPlant& plant) override;
  bool busy() const override { return inner_->busy(); }

  void inject(Fault f) { fault_ = f; }
  Fault fault() const { return fault_; }

 private:
  std::unique_ptr<Device> inner_;
  Fault fault_{Fault::None};
  bool failing_{false};  // the action in progress ends failed
};

}  // namespace mhm::agents
