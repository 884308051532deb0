#pragma once
// What the manager does about a fault (a failed report, a missing one) and
// about an agent that leaves service or comes back: the fault policy decides
// what the fault means for the agent and its disc; here the agent goes out
// of service, the work not yet started on it leaves the net, the requests
// concerned are planned again or end with the reason, and the discs left
// behind are brought home.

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
  FaultResponse(ManagerOutputs& out, FaultPolicy& faults, AgentService& service, Plan& plan, Executor& executor,
                RequestBook& book, Homing& homing);

  // Node `n` failed with `reason`, or (`timed_out`) its outcome is unknown.
  void fault(const NetNode& n, const std::string& reason, bool timed_out, TimeUs now);
  // The actions whose report is overdue at `now` are faults of unknown outcome.
  void time_out(TimeUs now);
  // `a`'s process is gone: its action in flight will never be reported.
  void agent_lost(AgentId a, TimeUs now);
  void take_out(AgentId a, OutOfService reason, const std::string& why, TimeUs now);
  void bring_in(AgentId a, OutOfService reason, TimeUs now);

 private:
  // The task's actions not yet started leave the net (they would act on a
  // plan that no longer holds); `task` is the task as it was before the fault.
  void withdraw_task(TaskId t, const Task& task, const std::string& why, TimeUs now);

  ManagerOutputs& out_;
  FaultPolicy& faults_;
  AgentService& service_;
  Plan& plan_;
  Executor& executor_;
  RequestBook& book_;
  Homing& homing_;
};

}  // namespace mhm::core
