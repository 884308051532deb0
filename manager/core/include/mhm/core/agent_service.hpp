#pragma once
// Which agents may take work. An agent is out of service for one or more
// reasons at once (an operator's maintenance, a dead process, faults); it is
// back in service when none holds.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "mhm/core/types.hpp"

namespace mhm::core {

enum class OutOfService : std::uint8_t {
  Operator,  // taken out for maintenance
  Dead,      // its process is gone
  Faulted,   // failed actions in a row, or an action never reported
};

const char* to_string(OutOfService reason);

class AgentService {
 public:
  bool in_service(AgentId a) const;
  bool out_for(AgentId a, OutOfService reason) const;
  // The last reason given, in words; empty while in service from the start.
  std::string why(AgentId a) const;

  // Takes `a` out for `reason`. True when it was in service until now.
  bool take_out(AgentId a, OutOfService reason, std::string why);
  // Lifts `reason` and any fault (a restarted agent, or one an operator put
  // back, is trusted again). nullopt when `a` was never out of service;
  // otherwise whether it is back in service by this call.
  std::optional<bool> bring_in(AgentId a, OutOfService reason);

  // Changes whenever what can take work may have changed.
  std::uint64_t version() const { return version_; }

 private:
  struct Reasons {
    bool operator_out{false};
    bool dead{false};
    bool faulted{false};
    std::string why;
    bool in() const { return !operator_out && !dead && !faulted; }
    bool& flag(OutOfService r);
  };
  std::map<AgentId, Reasons> agents_;
  std::uint64_t version_{0};
};

}  // namespace mhm::core
