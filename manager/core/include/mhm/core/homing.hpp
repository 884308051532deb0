#pragma once
// Homing: the work that brings discs home. A stop disconnects the post,
// ejects the disc and gives its column's list a return; a disc left where no
// work will take it (in a gripper, a carousel slot, a player, after a fault,
// a withdrawal or a restart) gets the macro action that brings it home, and
// a post left connected to no listener is disconnected.

#include "mhm/core/config.hpp"
#include "mhm/core/fault_policy.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/route_estimator.hpp"

namespace mhm::core {

class HintBook;
class ManagerOutputs;
class RequestBook;

class Homing {
 public:
  // `hints`: the discs fetched ahead from browsing hints are spoken for
  // (parked for a request) while it holds them.
  Homing(const PlantConfig& cfg, ManagerOutputs& out, HighLevelPlanner& planner, Plan& plan, LowLevelPlanner& low_level,
         const RouteEstimator& routes, const FaultPolicy& faults, const HintBook* hints = nullptr);

  // Disc `d` plays in player `p` to `post`: disconnect, eject, and a Return.
  void stop_playing(DiscId d, int p, PostId post, TimeUs now);
  // Work that will bring disc `d` home or to its listener is already there.
  bool has_work(DiscId d, const RequestBook& requests) const;
  // Every disc and post left behind gets its work.
  void recover(const RequestBook& requests, TimeUs now);

 private:
  void add_return(DiscId d, int p, TimeUs now);

  const PlantConfig& cfg_;
  ManagerOutputs& out_;
  HighLevelPlanner& planner_;
  Plan& plan_;
  LowLevelPlanner& low_level_;
  const RouteEstimator& routes_;
  const FaultPolicy& faults_;
  const HintBook* hints_;
};

}  // namespace mhm::core
