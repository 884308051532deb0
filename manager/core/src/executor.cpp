#include "mhm/core/executor.hpp"

#include <algorithm>

#include "mhm/core/manager.hpp"

namespace mhm::core {

Executor::Executor(const PlantConfig& cfg, const TimingModel& timing, Plan& plan, const AgentService& service,
                   ManagerOutputs& out)
    : cfg_(cfg), timing_(timing), plan_(plan), service_(service), out_(out) {}

void Executor::dispatch(TimeUs now, const std::function<void(const Task&)>& sending) {
  // Copy: sending never changes readiness, but a synchronous refusal might.
  const std::vector<NodeId> ready(plan_.net().ready().begin(), plan_.net().ready().end());
  const PlantState& current = plan_.current();
  for (NodeId id : ready) {
    const NetNode* n = plan_.net().find(id);
    if (n == nullptr || n->state != NodeState::Waiting) continue;
    const AgentId agent = n->action.agent;
    if (busy_.contains(agent) || !service_.in_service(agent)) continue;
    // The agent is idle and every action before it on its chain is done,
    // so the current state says exactly where it starts from: estimate the
    // motion again (an earlier plan may have been withdrawn since).
    if (n->action.kind == ActionKind::Move)
      plan_.set_estimate(id, timing_.move(current.gripper_level(agent.index), n->action.level));
    else if (n->action.kind == ActionKind::Rotate)
      plan_.set_estimate(id, timing_.rotate(current.carousel_angle(), n->action.angle_deg));
    const double allowed = cfg_.planner.timeout_factor * to_seconds(n->action.estimate) + cfg_.planner.timeout_margin_s;
    plan_.mark_sent(id, now, now + from_seconds(allowed));
    busy_.insert(agent);
    sending(plan_.task_copy(n->task));
    out_.send(plan_.net().with_causes(id));
  }
}

std::variant<NetNode, std::string> Executor::accept(const ActionReport& r) {
  const NetNode* found = plan_.net().find(r.id);
  if (found == nullptr || found->state != NodeState::Sent)
    return "ignored a report for unknown or unsent action " + std::to_string(r.id) + " from " + to_string(r.agent);
  if (found->action.agent != r.agent)
    return "ignored a report for action " + std::to_string(r.id) + " from " + to_string(r.agent) + ": it was sent to " +
           to_string(found->action.agent);
  busy_.erase(r.agent);
  return *found;
}

std::vector<NetNode> Executor::overdue(TimeUs now) const {
  std::vector<NetNode> late;
  for (const auto& [id, n] : plan_.net().nodes())
    if (n.state == NodeState::Sent && n.deadline <= now) late.push_back(n);
  return late;
}

std::vector<NetNode> Executor::in_flight_on(AgentId agent) const {
  std::vector<NetNode> lost;
  for (const auto& [id, n] : plan_.net().nodes())
    if (n.state == NodeState::Sent && n.action.agent == agent) lost.push_back(n);
  return lost;
}

TimeUs Executor::next_deadline() const {
  TimeUs due = kNever;
  for (const auto& [id, n] : plan_.net().nodes())
    if (n.state == NodeState::Sent) due = std::min(due, n.deadline);
  return due;
}

}  // namespace mhm::core
