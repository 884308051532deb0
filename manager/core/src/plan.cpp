#include "mhm/core/plan.hpp"

namespace mhm::core {

Plan::Plan(const PlantState& current) : current_(current), predicted_(current) {}

TaskId Plan::open(Task task) {
  const TaskId t = next_task_++;
  tasks_[t] = task;
  return t;
}

Task* Plan::task(TaskId t) {
  auto it = tasks_.find(t);
  return it == tasks_.end() ? nullptr : &it->second;
}

const Task* Plan::task(TaskId t) const {
  auto it = tasks_.find(t);
  return it == tasks_.end() ? nullptr : &it->second;
}

Task Plan::task_copy(TaskId t) const {
  auto it = tasks_.find(t);
  return it == tasks_.end() ? Task{} : it->second;
}

Added Plan::add(TaskId t, Action a, std::span<const NodeId> after, std::vector<AgentId> chains) {
  Added added;
  added.id = net_.add(a, t, after, std::move(chains));
  a.id = added.id;
  ++version_;
  added.refused = predicted_.apply(a);
  ++tasks_[t].nodes_left;
  return added;
}

void Plan::mark_sent(NodeId id, TimeUs now, TimeUs deadline) {
  const TaskId t = net_.find(id)->task;
  net_.mark_sent(id, now, deadline);
  if (Task* task = this->task(t)) task->started = true;
}

std::optional<Task> Plan::complete(NodeId id) {
  const NetNode* n = net_.find(id);
  if (n == nullptr) return std::nullopt;
  const TaskId t = n->task;
  const ActionKind kind = n->action.kind;
  net_.complete(id);
  std::optional<Task> playing;
  if (Task* task = this->task(t); task != nullptr && task->kind == TaskKind::Deliver && task->to_play > 0 &&
                                  (kind == ActionKind::Play || kind == ActionKind::Connect)) {
    if (--task->to_play == 0) playing = *task;
  }
  node_gone(t);
  return playing;
}

void Plan::drop(NodeId id) {
  const NetNode* n = net_.find(id);
  if (n == nullptr) return;
  const TaskId t = n->task;
  net_.remove(id);
  node_gone(t);
}

void Plan::withdraw(TaskId t) {
  for (NodeId id : net_.nodes_of(t)) {
    const NetNode* n = net_.find(id);
    if (n == nullptr || n->state != NodeState::Waiting) continue;
    net_.remove(id);
    node_gone(t);
  }
  rebase();
  if (Task* task = this->task(t)) task->to_play = 0;
}

void Plan::take_back(TaskId t) {
  for (NodeId id : net_.nodes_of(t)) net_.remove(id);
  tasks_.erase(t);
  rebase();
}

void Plan::rebase() {
  ++version_;
  predicted_ = current_;
  for (const auto& [id, n] : net_.nodes()) (void)predicted_.apply(n.action);
}

bool Plan::player_has_work(int p, int column) const {
  if (net_.last_on(player(p)) != 0) return true;
  for (const auto& [id, n] : net_.nodes())
    if (n.action.player == p || n.action.place == player_place(column, p)) return true;
  return false;
}

PlantState Plan::virtual_state() const {
  PlantState v = current_;
  for (const auto& [id, n] : net_.nodes())
    if (n.state == NodeState::Sent) (void)v.apply(n.action);
  return v;
}

void Plan::node_gone(TaskId t) {
  auto it = tasks_.find(t);
  if (it == tasks_.end()) return;
  if (--it->second.nodes_left <= 0) tasks_.erase(it);
}

}  // namespace mhm::core
