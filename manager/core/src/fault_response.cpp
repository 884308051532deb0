#include "mhm/core/fault_response.hpp"

#include <algorithm>
#include <set>

#include "mhm/core/manager.hpp"

namespace mhm::core {

FaultResponse::FaultResponse(const PlannerSpec& spec, ManagerOutputs& out, FaultPolicy& faults, AgentService& service,
                             Plan& plan, Executor& executor, RequestBook& book, Homing& homing)
    : silence_bound_(from_seconds(spec.silence_bound_s)),
      never_reached_after_(from_seconds(spec.never_reached_after_s)),
      out_(out),
      faults_(faults),
      service_(service),
      plan_(plan),
      executor_(executor),
      book_(book),
      homing_(homing) {}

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
  drop_with_dependents(n, what, now, true);
  homing_.recover(book_, now);
}

void FaultResponse::time_out(TimeUs now) {
  for (const NetNode& n : executor_.overdue(now)) {
    if (plan_.net().find(n.action.id) == nullptr) continue;  // an earlier fault withdrew it
    const auto silent = silent_.find(n.action.id);
    if (silent == silent_.end()) {
      // Its agent's next status says how it stands (heard_from).
      silent_[n.action.id] = Silent{.agent = n.action.agent, .heard_again = false, .overdue = true};
      plan_.set_deadline(n.action.id, now + silence_bound_);
      out_.note(now, "action " + std::to_string(n.action.id) + " of " + to_string(n.action.agent) +
                         " is overdue: waiting for its status");
      continue;
    }
    executor_.release(n.action.agent);
    const bool heard_again = silent->second.heard_again;
    const bool overdue = silent->second.overdue;
    silent_.erase(silent);
    if (overdue && !heard_again) {
      fault(n, "timed out", true, now);
      continue;
    }
    if (!heard_again) {
      fault(n, "its agent was not heard again within planner.silence_bound_s", true, now);
      continue;
    }
    // Nothing happened: its task and those after it are planned again.
    const std::string why = to_string(n.action.agent) + " never received action " + std::to_string(n.action.id);
    out_.note(now, why + ": planned again");
    drop_with_dependents(n, why, now, false);
    homing_.recover(book_, now);
  }
}

void FaultResponse::agent_lost(AgentId a, TimeUs now) {
  // A process gone and a link cut look the same from here, and a device
  // whose link is cut goes on: its action's end is its to tell once heard
  // again (heard_from). Meanwhile its disc stays promised to its request,
  // and the rest of its work goes back to the planner.
  for (const NetNode& n : executor_.in_flight_on(a)) {
    silent_[n.action.id] = Silent{.agent = a, .heard_again = false, .overdue = false};
    plan_.set_deadline(n.action.id, now + silence_bound_);
    out_.note(now, "action " + std::to_string(n.action.id) + " of " + to_string(a) + " waits for " + to_string(a) +
                       " to be heard again");
  }
  take_out(a, OutOfService::Dead, "its process is gone (liveliness lost)", now);
}

bool FaultResponse::awaits_word(AgentId a) const {
  return std::any_of(silent_.begin(), silent_.end(), [&](const auto& s) { return s.second.agent == a; });
}

std::optional<ActionReport> FaultResponse::heard_from(AgentId a, const AgentReturn& back, TimeUs now) {
  std::optional<ActionReport> ended;
  for (auto it = silent_.begin(); it != silent_.end();) {
    const NodeId id = it->first;
    const NetNode* n = plan_.net().find(id);
    if (it->second.agent != a || n == nullptr || n->state != NodeState::Sent) {
      it = it->second.agent == a ? silent_.erase(it) : std::next(it);
      continue;
    }
    if (back.last && back.last->id == id) {
      out_.note(now, to_string(a) + "'s status says how action " + std::to_string(id) + " ended");
      ended = back.last;
      it = silent_.erase(it);
    } else if (back.current == id && it->second.overdue) {
      // Still at it past its deadline: the device hangs.
      const NetNode hung = *n;
      it = silent_.erase(it);
      executor_.release(a);
      fault(hung, "timed out", true, now);
    } else if (back.current == id) {
      // Under way: its report comes on the link now up, as for any action.
      plan_.set_deadline(id, now + (n->deadline - n->sent_at));
      it = silent_.erase(it);
    } else if (back.restarted) {
      // A new process, whose record (written before each report leaves)
      // does not hold this action's end: the old one died before ending it,
      // and the device stands where the record says, as before the action.
      const NetNode lost = *n;
      it = silent_.erase(it);
      executor_.release(a);
      const std::string why = to_string(a) + " started again before it ended action " + std::to_string(id);
      out_.note(now, why + ": planned again");
      drop_with_dependents(lost, why, now, false);
      homing_.recover(book_, now);
    } else {
      // Counted from the first status heard again, not from each one.
      if (!it->second.heard_again) plan_.set_deadline(id, now + never_reached_after_);
      it->second.heard_again = true;
      ++it;
    }
  }
  return ended;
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
  for (TaskId t : affected) withdraw_task(t, plan_.task_copy(t), to_string(a) + " out of service: " + why, now, false);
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

void FaultResponse::withdraw_task(TaskId t, const Task& task, const std::string& why, TimeUs now, bool counts) {
  plan_.withdraw(t);
  book_.task_withdrawn(task, why, now, counts);
}

void FaultResponse::drop_with_dependents(const NetNode& n, const std::string& why, TimeUs now, bool counts) {
  std::set<TaskId> after;
  std::vector<NodeId> todo(n.children.begin(), n.children.end());
  std::set<NodeId> seen;
  while (!todo.empty()) {
    const NodeId id = todo.back();
    todo.pop_back();
    const NetNode* child = plan_.net().find(id);
    if (child == nullptr || !seen.insert(id).second) continue;
    if (child->task != n.task) after.insert(child->task);
    todo.insert(todo.end(), child->children.begin(), child->children.end());
  }
  const Task task = plan_.task_copy(n.task);
  plan_.drop(n.action.id);
  withdraw_task(n.task, task, why, now, counts);
  for (TaskId t : after) withdraw_task(t, plan_.task_copy(t), "an action before it did not happen: " + why, now, false);
}

}  // namespace mhm::core
