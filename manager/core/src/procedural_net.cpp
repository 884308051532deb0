#include "mhm/core/procedural_net.hpp"

#include <algorithm>

namespace mhm::core {

NodeId ProceduralNet::add(Action a, TaskId task, std::span<const NodeId> after, std::vector<AgentId> chains) {
  const NodeId id = next_id_++;
  a.id = id;
  NetNode n;
  n.action = a;
  n.task = task;
  n.chains = std::move(chains);
  auto add_parent = [&](NodeId p) {
    if (p == 0 || !nodes_.contains(p)) return;
    if (std::find(n.parents.begin(), n.parents.end(), p) == n.parents.end()) n.parents.push_back(p);
  };
  for (AgentId agent : n.chains) {
    add_parent(last_on(agent));
    last_[agent] = id;
    ++waiting_[agent];
  }
  for (NodeId p : after) add_parent(p);
  for (NodeId p : n.parents) {
    NetNode& parent = nodes_.at(p);
    parent.children.push_back(id);
  }
  update_ready(id, n);
  nodes_.emplace(id, std::move(n));
  return id;
}

const NetNode* ProceduralNet::find(NodeId id) const {
  auto it = nodes_.find(id);
  return it == nodes_.end() ? nullptr : &it->second;
}

void ProceduralNet::update_ready(NodeId id, const NetNode& n) {
  if (n.state == NodeState::Waiting && n.parents.empty())
    ready_.insert(id);
  else
    ready_.erase(id);
}

void ProceduralNet::mark_sent(NodeId id, TimeUs now, TimeUs deadline) {
  NetNode& n = nodes_.at(id);
  if (n.state == NodeState::Sent) return;
  n.state = NodeState::Sent;
  n.sent_at = now;
  n.deadline = deadline;
  ++sent_;
  for (AgentId agent : n.chains) --waiting_[agent];
  ready_.erase(id);
}

void ProceduralNet::set_deadline(NodeId id, TimeUs deadline) { nodes_.at(id).deadline = deadline; }

void ProceduralNet::set_estimate(NodeId id, TimeUs estimate) { nodes_.at(id).action.estimate = estimate; }

void ProceduralNet::complete(NodeId id) {
  if (const NetNode* n = find(id))
    for (NodeId c : n->children) {
      NetNode& child = nodes_.at(c);
      if (child.action.agent != n->action.agent) child.foreign_done.push_back(id);
    }
  remove(id);
}

Action ProceduralNet::with_causes(NodeId id) const {
  const NetNode& n = nodes_.at(id);
  Action a = n.action;
  a.causes = n.foreign_done;
  return a;
}

void ProceduralNet::remove(NodeId id) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return;
  NetNode n = std::move(it->second);
  nodes_.erase(it);
  ready_.erase(id);
  if (n.state == NodeState::Sent)
    --sent_;
  else
    for (AgentId agent : n.chains) --waiting_[agent];
  for (NodeId p : n.parents) {
    auto& kids = nodes_.at(p).children;
    kids.erase(std::remove(kids.begin(), kids.end(), id), kids.end());
  }
  for (NodeId c : n.children) {
    NetNode& child = nodes_.at(c);
    child.parents.erase(std::remove(child.parents.begin(), child.parents.end(), id), child.parents.end());
    for (NodeId p : n.parents) {
      if (std::find(child.parents.begin(), child.parents.end(), p) != child.parents.end()) continue;
      child.parents.push_back(p);
      nodes_.at(p).children.push_back(c);
    }
    update_ready(c, child);
  }
  for (AgentId agent : n.chains) {
    auto l = last_.find(agent);
    if (l == last_.end() || l->second != id) continue;
    // The new tail is this node's predecessor on the same chain, if any.
    NodeId prev = 0;
    for (NodeId p : n.parents) {
      const auto& pc = nodes_.at(p).chains;
      if (std::find(pc.begin(), pc.end(), agent) != pc.end()) prev = std::max(prev, p);
    }
    if (prev == 0)
      last_.erase(l);
    else
      l->second = prev;
  }
}

std::vector<NodeId> ProceduralNet::nodes_of(TaskId task) const {
  std::vector<NodeId> out;
  for (const auto& [id, n] : nodes_)
    if (n.task == task) out.push_back(id);
  return out;
}

int ProceduralNet::waiting_on(AgentId agent) const {
  auto it = waiting_.find(agent);
  return it == waiting_.end() ? 0 : it->second;
}

NodeId ProceduralNet::last_on(AgentId agent) const {
  auto it = last_.find(agent);
  return it == last_.end() ? 0 : it->second;
}

}  // namespace mhm::core
