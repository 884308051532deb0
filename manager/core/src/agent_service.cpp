#include "mhm/core/agent_service.hpp"

namespace mhm::core {

const char* to_string(OutOfService reason) {
  switch (reason) {
    case OutOfService::Operator:
      return "operator";
    case OutOfService::Dead:
      return "dead";
    case OutOfService::Faulted:
      return "faulted";
  }
  return "?";
}

bool& AgentService::Reasons::flag(OutOfService r) {
  switch (r) {
    case OutOfService::Operator:
      return operator_out;
    case OutOfService::Dead:
      return dead;
    case OutOfService::Faulted:
      break;
  }
  return faulted;
}

bool AgentService::in_service(AgentId a) const {
  auto it = agents_.find(a);
  return it == agents_.end() || it->second.in();
}

bool AgentService::out_for(AgentId a, OutOfService reason) const {
  auto it = agents_.find(a);
  if (it == agents_.end()) return false;
  Reasons r = it->second;
  return r.flag(reason);
}

std::string AgentService::why(AgentId a) const {
  auto it = agents_.find(a);
  return it == agents_.end() ? std::string{} : it->second.why;
}

bool AgentService::take_out(AgentId a, OutOfService reason, std::string why) {
  Reasons& r = agents_[a];
  const bool was_in = r.in();
  ++version_;
  r.flag(reason) = true;
  r.why = std::move(why);
  return was_in;
}

std::optional<bool> AgentService::bring_in(AgentId a, OutOfService reason) {
  auto it = agents_.find(a);
  if (it == agents_.end()) return std::nullopt;
  Reasons& r = it->second;
  const bool was_in = r.in();
  ++version_;
  r.flag(reason) = false;
  r.faulted = false;
  return !was_in && r.in();
}

}  // namespace mhm::core
