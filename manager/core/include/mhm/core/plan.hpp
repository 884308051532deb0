#pragma once
// The plan: the procedural net, the tasks its actions belong to, and the
// predicted state (the paper's state predictor: the current state after every
// action in the net), kept in step. Every change of the net goes through
// here, so the predicted state and its version can never fall behind it.
//
// A task is one committed macro action (or a stop, a housekeeping move) while
// its actions are in the net; it leaves with its last action.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "mhm/core/plant_state.hpp"
#include "mhm/core/procedural_net.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

// Prefetch: a hinted disc fetched ahead to a player's tray and loaded, with
// no request yet; a request for it turns the task into its Deliver.
enum class TaskKind : std::uint8_t { Deliver, Return, Stow, Relocate, Park, Stop, Prefetch };

struct Task {
  TaskKind kind{TaskKind::Deliver};
  RequestId request{0};
  DiscId disc{kNoDisc};
  int player{-1};
  PostId post{-1};
  int nodes_left{0};
  bool started{false};  // an action of it has been sent (or, at a restart, the plant had
                        // begun it): the plant has begun to change
  int to_play{0};       // Deliver: Play and Connect still to end
  NodeId connect{0};    // Deliver: the Connect node
};

// A node added to the plan; `refused` says why the predicted state could not
// apply it (a planner bug: the device will refuse too and the fault path
// recovers).
struct Added {
  NodeId id{0};
  std::optional<std::string> refused;
};

class Plan {
 public:
  // `current` is the manager's current state; the plan reads it whenever the
  // predicted state is computed again.
  explicit Plan(const PlantState& current);

  // A new task; its actions are added with add().
  TaskId open(Task task);
  Task* task(TaskId t);
  const Task* task(TaskId t) const;
  // The task as it is, or a default one when it has left.
  Task task_copy(TaskId t) const;

  Added add(TaskId t, Action a, std::span<const NodeId> after, std::vector<AgentId> chains);
  // Sends a node: it is in flight until its report or deadline; its task has started.
  void mark_sent(NodeId id, TimeUs now, TimeUs deadline);
  void set_estimate(NodeId id, TimeUs estimate) { net_.set_estimate(id, estimate); }
  // A node in flight waits for its report until `deadline` (its agent fell silent).
  void set_deadline(NodeId id, TimeUs deadline) { net_.set_deadline(id, deadline); }
  // A node reported done. Returns the delivery whose last Play or Connect it
  // was: its disc now plays to its post.
  std::optional<Task> complete(NodeId id);
  // A node failed or lost: it leaves the net (its task is withdrawn next).
  void drop(NodeId id);
  // The task's actions not yet sent leave the net; what is in flight just
  // ends (a delivery will not play).
  void withdraw(TaskId t);
  // Nothing of the task was sent: all of it leaves, as if never planned.
  void take_back(TaskId t);
  // The current state changed other than by a report (a restart, an audit):
  // the predicted state is computed again from it.
  void rebase();

  const ProceduralNet& net() const { return net_; }
  const PlantState& predicted() const { return predicted_; }
  const PlantState& current() const { return current_; }
  // Some action in the net is on player `p` (of `column`), or at its tray.
  bool player_has_work(int p, int column) const;
  // The current state after the actions in flight.
  PlantState virtual_state() const;
  // Changes whenever the predicted state may have: caches keyed on it are valid while it holds.
  std::uint64_t version() const { return version_; }
  void resume_ids_from(NodeId first) { net_.resume_ids_from(first); }

 private:
  void node_gone(TaskId t);
  const PlantState& current_;
  ProceduralNet net_;
  PlantState predicted_;
  std::unordered_map<TaskId, Task> tasks_;
  TaskId next_task_{1};
  std::uint64_t version_{0};
};

}  // namespace mhm::core
