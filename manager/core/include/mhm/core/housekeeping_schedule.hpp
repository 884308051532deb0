#pragma once
// When the housekeeper works: a column whose linear element has had nothing
// to do for `idle_delay_s` gets the housekeeper's one proposed move (a
// relocation or a park), expanded into the plan; a column with nothing worth
// doing is settled until a request for one of its discs, or a report of its
// linear element, may change that.

#include <functional>
#include <vector>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/config.hpp"
#include "mhm/core/executor.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/housekeeper.hpp"
#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/plan.hpp"

namespace mhm::core {

class HousekeepingSchedule {
 public:
  // `popularity` gives each disc's popularity at a time.
  HousekeepingSchedule(const PlantConfig& cfg, const Housekeeper& housekeeper, const HighLevelPlanner& planner,
                       Plan& plan, const Executor& executor, const AgentService& service, LowLevelPlanner& low_level,
                       std::function<const std::vector<double>&(TimeUs)> popularity);

  // Disc `d` was requested: popularity is weighed within a column, and decay
  // scales every disc alike, so only its column may want another arrangement.
  void requested(DiscId d);
  // `a` reported: a linear element's column may have changed.
  void reported(AgentId a);
  // Starts the moves due at `now`; `has_work` says a disc is already spoken for.
  void run(TimeUs now, const std::function<bool(DiscId)>& has_work);
  // When the next column's idle delay ends, kNever when none waits.
  TimeUs due() const;
  // Nothing of the column's own is waiting or under way, its gripper empty:
  // the idle time housekeeping and fetching ahead may use.
  bool column_idle(int c) const;

 private:
  const PlantConfig& cfg_;
  const Housekeeper& housekeeper_;
  const HighLevelPlanner& planner_;
  Plan& plan_;
  const Executor& executor_;
  const AgentService& service_;
  LowLevelPlanner& low_level_;
  std::function<const std::vector<double>&(TimeUs)> popularity_;
  std::vector<TimeUs> idle_since_;  // kNever while it has work
  std::vector<bool> settled_;       // nothing worth doing until a change
};

}  // namespace mhm::core
