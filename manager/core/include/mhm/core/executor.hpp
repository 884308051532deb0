#pragma once
// The paper's executor: sends every action of the procedural net whose
// parents are done to its agent, once that agent is idle and in service;
// matches the end-of-action reports to what was sent; and finds the actions
// whose report is overdue.

#include <functional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/config.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/timing.hpp"

namespace mhm::core {

class ManagerOutputs;

class Executor {
 public:
  Executor(const PlantConfig& cfg, const TimingModel& timing, Plan& plan, const AgentService& service,
           ManagerOutputs& out);

  // Sends what can start. `sending` hears of each action's task just before
  // the action goes out (a delivery's first action makes its request executing).
  void dispatch(TimeUs now, const std::function<void(const Task&)>& sending);

  // The node a report ends (its agent is idle again), or why the report is
  // ignored: an unknown or unsent action, or one sent to another agent.
  std::variant<NetNode, std::string> accept(const ActionReport& report);
  // Actions in flight whose deadline has passed, in the order sent.
  std::vector<NetNode> overdue(TimeUs now) const;
  // Actions in flight on `agent` (its one action, if any).
  std::vector<NetNode> in_flight_on(AgentId agent) const;
  // `agent`'s action will not be reported (it timed out, the agent died).
  void release(AgentId agent) { busy_.erase(agent); }
  bool busy(AgentId agent) const { return busy_.contains(agent); }
  // The earliest deadline in flight, kNever when none.
  TimeUs next_deadline() const;

 private:
  const PlantConfig& cfg_;
  const TimingModel& timing_;
  Plan& plan_;
  const AgentService& service_;
  ManagerOutputs& out_;
  std::set<AgentId> busy_;  // an action of theirs is in flight
};

}  // namespace mhm::core
