#include "mhm/agents/faulty_device.hpp"

namespace mhm::agents {

const char* to_string(Fault f) {
  switch (f) {
    case Fault::None:
      return "none";
    case Fault::FailNext:
      return "fail-next";
    case Fault::HangNext:
      return "hang-next";
    case Fault::Jam:
      return "jam";
  }
  return "?";
}

Begun FaultyDevice::begin(const core::Action& a, PhysicalPlant& plant) {
  if (fault_ == Fault::Jam && a.agent == id() && !inner_->busy()) return Begun{false, "jammed", 0, false};
  Begun b = inner_->begin(a, plant);
  // A refused action spends no fault: the fault is for the next action done.
  if (!b.ok) return b;
  if (fault_ == Fault::HangNext) {
    // The action is lost: no end will come, and the device is free again.
    fault_ = Fault::None;
    inner_->halt(a, plant);
    b.hangs = true;
    return b;
  }
  failing_ = fault_ == Fault::FailNext;
  if (failing_) fault_ = Fault::None;
  return b;
}

std::optional<std::string> FaultyDevice::end(const core::Action& a, PhysicalPlant& plant) {
  if (!failing_) return inner_->end(a, plant);
  failing_ = false;
  inner_->halt(a, plant);
  return core::to_string(a.kind) + std::string(" failed (injected fault)");
}

void FaultyDevice::halt(const core::Action& a, PhysicalPlant& plant) {
  failing_ = false;
  inner_->halt(a, plant);
}

}  // namespace mhm::agents
