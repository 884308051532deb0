#pragma once
// The paper's low-level planner: a committed macro action's route becomes
// elementary actions in the plan's procedural net, each timed by the timing
// model from where the predicted state leaves its agent, with the arcs that
// keep agents that meet (the carousel hand-off, a player and the gripper at
// its tray, the switching matrix's post and player) in order.

#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/route.hpp"
#include "mhm/core/timing.hpp"

namespace mhm::core {

class ManagerOutputs;

class LowLevelPlanner {
 public:
  // `out` hears of a plan the predicted state refuses (a planner bug).
  LowLevelPlanner(const PlantConfig& cfg, const TimingModel& timing, Plan& plan, ManagerOutputs& out);

  // The whole route of task `t` for disc `d`: acquire, hand over through the
  // carousel if the route says so, then place on a shelf or deliver to a
  // player (place, load, play, and the post connected; the task's post).
  // A Prefetch task's route ends with the disc loaded and paused (no play,
  // no post connected).
  void expand(TaskId t, const Route& r, DiscId d, TimeUs now);

  // The end of a delivery from a disc already in player `p` (on the tray,
  // loaded): load if needed, play, and connect the task's post unless it is
  // already connected to `p`. For a request that finds its disc there (a
  // prefetch, a restart); `after_place` is the node that puts it there, if
  // still in the net.
  void finish_delivery(TaskId t, int p, DiscId d, PlayerMode mode, NodeId after_place, TimeUs now);

  // Single actions, for stops, recoveries and housekeeping parks.
  NodeId move(TaskId t, int column, int level, TimeUs now);
  NodeId player_action(TaskId t, ActionKind k, int p, DiscId d, std::vector<NodeId> after, TimeUs now);
  // Connect or Disconnect `post` and player `p`. The matrix serves posts
  // independently, so its actions are not chained in one line; only actions
  // on the same post or player keep their order.
  NodeId switching(TaskId t, ActionKind k, PostId post, int p, std::vector<NodeId> after, TimeUs now);
  // A Connect or Disconnect of `post` is still in the net.
  bool switching_pending(PostId post) const;

 private:
  NodeId add(TaskId t, const Action& a, std::vector<NodeId> after, std::vector<AgentId> chains, TimeUs now);
  NodeId rotate(TaskId t, double angle, TimeUs now);
  // Pick or place by a gripper; at the carousel port it also holds the carousel.
  NodeId hand(TaskId t, ActionKind k, int column, Place place, DiscId d, std::vector<NodeId> after, TimeUs now);

  const PlantConfig& cfg_;
  const TimingModel& timing_;
  Plan& plan_;
  ManagerOutputs& out_;
  std::vector<NodeId> matrix_post_;    // the last switching action of each post
  std::vector<NodeId> matrix_player_;  // and of each player
};

}  // namespace mhm::core
