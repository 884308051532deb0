#pragma once
// What the manager does about a fault (a failed report, a missing one) and
// about an agent that leaves service or comes back: the fault policy decides
// what the fault means for the agent and its disc; here the agent goes out
// of service, the work not yet started on it leaves the net, the requests
// concerned are planned again or end with the reason, and the discs left
// behind are brought home.

#include <map>
#include <optional>
#include <string>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/executor.hpp"
#include "mhm/core/fault_policy.hpp"
#include "mhm/core/homing.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/request_book.hpp"

namespace mhm::core {

class FaultResponse {
 public:
  // `spec`: the bounds of waiting for a silent agent's word.
  FaultResponse(const PlannerSpec& spec, ManagerOutputs& out, FaultPolicy& faults, AgentService& service, Plan& plan,
                Executor& executor, RequestBook& book, Homing& homing);

  // Node `n` failed with `reason`, or (`timed_out`) its outcome is unknown.
  void fault(const NetNode& n, const std::string& reason, bool timed_out, TimeUs now);
  // An action whose report is overdue at `now` waits for its agent's next
  // status (its report may be lost: a link cut past the participant lease
  // loses it); one overdue again, or hung by that status, is a fault of
  // unknown outcome.
  void time_out(TimeUs now);
  // `a` fell silent (its process gone, its link cut): out of service; its
  // action in flight waits for its word rather than being taken as lost.
  void agent_lost(AgentId a, TimeUs now);
  // `a` is heard again (each status of it, until its waiting action is
  // settled): how that action ended, if its status says (the caller applies
  // it as the report); else it is under way or, a little later, known never
  // to have reached `a`.
  std::optional<ActionReport> heard_from(AgentId a, const AgentReturn& back, TimeUs now);
  bool awaits_word(AgentId a) const;
  void take_out(AgentId a, OutOfService reason, const std::string& why, TimeUs now);
  void bring_in(AgentId a, OutOfService reason, TimeUs now);

 private:
  // The task's actions not yet started leave the net (they would act on a
  // plan that no longer holds); `task` is the task as it was before the fault.
  void withdraw_task(TaskId t, const Task& task, const std::string& why, TimeUs now, bool counts = true);
  // `n` leaves the net, and with it the tasks of every action after it,
  // which would act on its effect; `counts`: for `n`'s own task, a fault.
  void drop_with_dependents(const NetNode& n, const std::string& why, TimeUs now, bool counts);
  // An action waiting for its silent agent's word, by node.
  struct Silent {
    AgentId agent;
    bool heard_again{false};
    // Past its deadline while its agent was heard: lost report or hung device.
    bool overdue{false};
  };
  std::map<NodeId, Silent> silent_;

  TimeUs silence_bound_;
  TimeUs never_reached_after_;
  ManagerOutputs& out_;
  FaultPolicy& faults_;
  AgentService& service_;
  Plan& plan_;
  Executor& executor_;
  RequestBook& book_;
  Homing& homing_;
};

}  // namespace mhm::core
