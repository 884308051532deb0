#pragma once
// The procedural net (Sacerdoti 1975; Tate 1990, as the paper uses it):
// nodes are elementary actions, arcs are precedence. An action is sent only
// when every parent has been reported done. Actions of one agent are chained
// in the order they were added; actions of different agents that meet (the
// carousel hand-off) get explicit arcs; everything else runs in parallel.
//
// Only unfinished nodes are kept: a node leaves the net when it is done, so
// the net's size is the work still ahead, and "the state after every action
// in the net" (the predicted state) is the virtual state plus the nodes here.

#include <cstdint>
#include <algorithm>
#include <map>
#include <set>
#include <span>
#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::core {

using NodeId = ActionId;  // a node's id is the action id its agent sees
using TaskId = std::uint64_t;

enum class NodeState : std::uint8_t { Waiting, Sent };

struct NetNode {
  Action action;
  TaskId task{0};
  NodeState state{NodeState::Waiting};
  std::vector<NodeId> parents;       // unfinished ones only
  std::vector<NodeId> foreign_done;  // parents of other agents reported done
  std::vector<NodeId> children;
  // Agents whose chains this node is on: its own agent (unless unchained)
  // plus those it holds, e.g. the carousel during a pick at its port.
  std::vector<AgentId> chains;
  TimeUs sent_at{0};
  TimeUs deadline{kNever};
};

class ProceduralNet {
 public:
  // Adds `a` (its id is assigned here and returned) after the last node of
  // every agent in `chains` and after each node of `after` still in the net.
  NodeId add(Action a, TaskId task, std::span<const NodeId> after, std::vector<AgentId> chains);

  const NetNode* find(NodeId id) const;
  // Nodes waiting whose parents are all done, in the order they were added.
  const std::set<NodeId>& ready() const { return ready_; }
  void mark_sent(NodeId id, TimeUs now, TimeUs deadline);
  void set_deadline(NodeId id, TimeUs deadline);
  void set_estimate(NodeId id, TimeUs estimate);
  // Removes a node reported done; its children lose a parent.
  void complete(NodeId id);
  // The node's action as it is sent: its causes are its parents addressed to
  // other agents, all reported done by then (core::Action::causes).
  Action with_causes(NodeId id) const;
  // Removes a node (failed, or abandoned with its task); the nodes that came
  // after it on an agent chain inherit its parents, so order is kept.
  void remove(NodeId id);
  // Every node of the task, in the order added.
  std::vector<NodeId> nodes_of(TaskId task) const;

  // Nodes not yet sent that are on `agent`'s chain.
  int waiting_on(AgentId agent) const;
  // Ids from here on are at least `first`: a restarted manager goes on
  // from its store's count, so a late report of an action sent before the
  // crash can never be taken for one of a new action (same id).
  void resume_ids_from(NodeId first) { next_id_ = std::max(next_id_, first); }
  NodeId next_id() const { return next_id_; }
  // The last node on an agent's chain, 0 when none.
  NodeId last_on(AgentId agent) const;
  bool empty() const { return nodes_.empty(); }
  std::size_t size() const { return nodes_.size(); }
  std::size_t in_flight() const { return sent_; }
  // All nodes in the order they were added (a valid execution order).
  const std::map<NodeId, NetNode>& nodes() const { return nodes_; }

 private:
  void update_ready(NodeId id, const NetNode& n);
  NodeId next_id_{1};
  std::map<NodeId, NetNode> nodes_;
  std::set<NodeId> ready_;
  std::map<AgentId, NodeId> last_;
  std::map<AgentId, int> waiting_;
  std::size_t sent_{0};
};

}  // namespace mhm::core
