#pragma once
// The route estimator that feeds the high-level planner: for a macro action,
// the route it would take from the predicted state (the paper's step (i):
// which player, shelf, carousel slot) and its estimated duration, the
// figure the planner's policy orders macro actions by. nullopt when the
// macro action cannot start now (its disc in transit or uncertain, its
// agents out of service, no free player or shelf).

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/config.hpp"
#include "mhm/core/fault_policy.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/housekeeper.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/route.hpp"
#include "mhm/core/timing.hpp"

namespace mhm::core {

class RouteEstimator {
 public:
  // `popularity` gives each disc's popularity at a time (a return's shelf fits it).
  RouteEstimator(const PlantConfig& cfg, const TimingModel& timing, const Plan& plan, const AgentService& service,
                 const FaultPolicy& faults, const Housekeeper& housekeeper,
                 std::function<const std::vector<double>&(TimeUs)> popularity);

  std::optional<Route> route(const MacroAction& m, TimeUs now);
  // The column whose gripper can acquire the disc, -1 if none can now
  // (`preferred` for a disc in a carousel slot).
  int acquiring_column(DiscId d, int preferred) const;
  int first_column_in_service() const;

 private:
  // Per column, what a transfer into it needs (a free player near the port,
  // a spare shelf), valid while the plan and agent service are unchanged:
  // the planner asks it for every pending macro action, and under overload
  // there are many.
  struct Intake {
    int player{-1};
    bool spare{false};
  };
  bool player_free(int p) const;
  int nearest_free_player(int column, int from_level) const;
  bool has_spare_shelf(int column) const;
  const std::vector<Intake>& intake() const;
  int empty_slot_nearest(int column) const;
  double acquire_s(int column, const Place& src, int& at_level) const;
  void finish_estimate(Route& r, double acquired_s, int level) const;
  bool gripper_can_carry(int column, DiscId d) const;
  std::optional<Route> route_deliver(const MacroAction& m) const;
  std::optional<Route> route_home(const MacroAction& m, TimeUs now);

  const PlantConfig& cfg_;
  const TimingModel& timing_;
  const Plan& plan_;
  const AgentService& service_;
  const FaultPolicy& faults_;
  const Housekeeper& housekeeper_;
  std::function<const std::vector<double>&(TimeUs)> popularity_;
  mutable std::uint64_t intake_plan_{~0ULL};
  mutable std::uint64_t intake_service_{~0ULL};
  mutable std::vector<Intake> intake_cache_;
};

}  // namespace mhm::core
