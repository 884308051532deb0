#pragma once
// What a failed or unreported action means for its agent and its disc: an
// agent whose actions fail three times in a row, or that never reports one,
// goes out of service; a disc whose actions fail three times in a row (by
// any agents), or whose action's outcome is unknown, becomes uncertain: no
// request is promised it until an audit finds it.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::core {

class FaultPolicy {
 public:
  static constexpr int kFailuresOutOfService = 3;
  static constexpr int kFailuresUncertain = 3;
  // A request is tried once more after a fault.
  static constexpr int kMaxAttempts = 2;

  explicit FaultPolicy(int discs);

  // `a` failed (or, `timed_out`, was never reported: its outcome is unknown).
  // What that means for its agent: why it goes out of service, if it does.
  std::optional<std::string> agent_failed(const Action& a, bool timed_out);
  // And for its disc: why its whereabouts became uncertain by this fault, if
  // they did (empty for a timeout, whose agent's reason says it).
  std::optional<std::string> disc_failed(const Action& a, bool timed_out);
  // `a` was reported done: its agent and its disc start counting afresh.
  void on_success(const Action& a);
  // A restarted agent, or one an operator put back, is trusted again.
  void trust(AgentId a) { failures_[a] = 0; }

  bool uncertain(DiscId d) const { return known(d) && uncertain_[static_cast<std::size_t>(d)]; }
  // An audit or a restart decides: found (false) or not found (true).
  void set_uncertain(DiscId d, bool uncertain);
  std::vector<DiscId> uncertain_discs() const;

 private:
  bool known(DiscId d) const { return d >= 0 && static_cast<std::size_t>(d) < uncertain_.size(); }
  std::vector<bool> uncertain_;
  std::map<AgentId, int> failures_;      // failed actions since the agent's last success
  std::map<DiscId, int> disc_failures_;  // failed actions on a disc since its last success
};

}  // namespace mhm::core
