#include "mhm/core/fault_policy.hpp"

namespace mhm::core {

FaultPolicy::FaultPolicy(int discs) : uncertain_(static_cast<std::size_t>(discs), false) {}

std::optional<std::string> FaultPolicy::agent_failed(const Action& a, bool timed_out) {
  if (timed_out) return "no end-of-action report for action " + std::to_string(a.id);
  if (++failures_[a.agent] >= kFailuresOutOfService)
    return std::to_string(failures_[a.agent]) + " failed actions in a row";
  return std::nullopt;
}

std::optional<std::string> FaultPolicy::disc_failed(const Action& a, bool timed_out) {
  const DiscId d = a.disc;
  if (!known(d)) return std::nullopt;
  if (timed_out) {
    uncertain_[static_cast<std::size_t>(d)] = true;
    return "";
  }
  if (++disc_failures_[d] < kFailuresUncertain || uncertain(d)) return std::nullopt;
  uncertain_[static_cast<std::size_t>(d)] = true;
  return "disc " + std::to_string(d) + ": " + std::to_string(disc_failures_[d]) +
         " failed actions in a row: its whereabouts are uncertain until an audit";
}

void FaultPolicy::on_success(const Action& a) {
  failures_[a.agent] = 0;
  if (a.disc != kNoDisc) disc_failures_.erase(a.disc);
}

void FaultPolicy::set_uncertain(DiscId d, bool uncertain) {
  if (!known(d)) return;
  uncertain_[static_cast<std::size_t>(d)] = uncertain;
  disc_failures_.erase(d);
}

std::vector<DiscId> FaultPolicy::uncertain_discs() const {
  std::vector<DiscId> out;
  for (std::size_t d = 0; d < uncertain_.size(); ++d)
    if (uncertain_[d]) out.push_back(static_cast<DiscId>(d));
  return out;
}

}  // namespace mhm::core
