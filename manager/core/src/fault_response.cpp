#include "mhm/core/fault_response.hpp"

#include <algorithm>
#include <set>

#include "mhm/core/manager.hpp"

namespace mhm::core {

FaultResponse::FaultResponse(ManagerOutputs& out, FaultPolicy& faults, AgentService& service, Plan& plan,
                             Executor& executor, RequestBook& book, Homing& homing)
    : out_(out), faults_(faults), service_(service), plan_(plan), executor_(executor), book_(book), homing_(homing) {}

void FaultResponse::fault(const NetNode& n, const std::string& reason, bool timed_out, TimeUs now) {
  const AgentId agent = n.action.agent;
  const std::string what = to_string(agent) + " " + to_string(n.action.kind) + ": " + reason;
  out_.note(now, "fault: " + what);
  // The order matters: a timeout's disc is uncertain before its agent goes
  // out of service; a failure takes the agent out before its disc's doubt.
  if (timed_out) {
    // The outcome is unknown: the disc it handled is not promised to anyone
    // until an audit finds it, and the agent is out of service.
    (void)faults_.disc_failed(n.action, true);
    book_.fail_waiting_for_uncertain(now);
    take_out(agent, OutOfService::Faulted, *faults_.agent_failed(n.action, true), now);
  } else {
    if (auto why = faults_.agent_failed(n.action, false)) take_out(agent, OutOfService::Faulted, *why, now);
    if (auto why = faults_.disc_failed(n.action, false)) {
      out_.note(now, *why);
      book_.fail_waiting_for_uncertain(now);
    }
  }
  const Task task = plan_.task_copy(n.task);
  plan_.drop(n.action.id);
  withdraw_task(n.task, task, what, now);
  homing_.recover(book_, now);
}

void FaultResponse::time_out(TimeUs now) {
  for (const NetNode& n : executor_.overdue(now)) {
    if (plan_.net().find(n.action.id) == nullptr) continue;  // an earlier fault withdrew it
    executor_.release(n.action.agent);
    fault(n, "timed out", true, now);
  }
}

void FaultResponse::agent_lost(AgentId a, TimeUs now) {
  // First its action in flight: a fault of unknown outcome that makes its
  // disc uncertain (so its request fails with the reason rather than being
  // planned again for a disc nobody can promise); then the rest of its work
  // goes back to the planner.
  for (const NetNode& n : executor_.in_flight_on(a)) {
    executor_.release(a);
    fault(n, "agent died during the action", true, now);
  }
  take_out(a, OutOfService::Dead, "its process is gone (liveliness lost)", now);
}

void FaultResponse::take_out(AgentId a, OutOfService reason, const std::string& why, TimeUs now) {
  if (!service_.take_out(a, reason, why)) return;
  out_.note(now, to_string(a) + " out of service: " + why);
  // Work not yet started on it goes back to the planner.
  std::set<TaskId> affected;
  for (const auto& [id, n] : plan_.net().nodes()) {
    if (n.state != NodeState::Waiting) continue;
    if (n.action.agent == a || std::find(n.chains.begin(), n.chains.end(), a) != n.chains.end())
      affected.insert(n.task);
  }
  for (TaskId t : affected) withdraw_task(t, plan_.task_copy(t), to_string(a) + " out of service: " + why, now);
  homing_.recover(book_, now);
  book_.explain_waits(now);
}

void FaultResponse::bring_in(AgentId a, OutOfService reason, TimeUs now) {
  const std::optional<bool> back = service_.bring_in(a, reason);
  if (!back) return;
  faults_.trust(a);
  if (*back) {
    out_.note(now, to_string(a) + " back in service");
    book_.explain_waits(now);
  }
}

void FaultResponse::withdraw_task(TaskId t, const Task& task, const std::string& why, TimeUs now) {
  plan_.withdraw(t);
  book_.task_withdrawn(task, why, now);
}

}  // namespace mhm::core
