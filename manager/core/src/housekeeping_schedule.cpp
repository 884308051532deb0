#include "mhm/core/housekeeping_schedule.hpp"

#include <algorithm>

#include "mhm/core/route.hpp"

namespace mhm::core {

namespace {
std::size_t ix(int i) { return static_cast<std::size_t>(i); }
}  // namespace

HousekeepingSchedule::HousekeepingSchedule(const PlantConfig& cfg, const Housekeeper& housekeeper,
                                           const HighLevelPlanner& planner, Plan& plan, const Executor& executor,
                                           const AgentService& service, LowLevelPlanner& low_level,
                                           std::function<const std::vector<double>&(TimeUs)> popularity)
    : cfg_(cfg),
      housekeeper_(housekeeper),
      planner_(planner),
      plan_(plan),
      executor_(executor),
      service_(service),
      low_level_(low_level),
      popularity_(std::move(popularity)),
      idle_since_(ix(cfg.columns), kNever),
      settled_(ix(cfg.columns), false) {}

void HousekeepingSchedule::requested(DiscId d) {
  const Place w = plan_.predicted().where(d);
  if (w.kind == PlaceKind::Shelf) settled_[ix(w.column)] = false;
}

void HousekeepingSchedule::reported(AgentId a) {
  if (a.kind == AgentKind::LinearElement) settled_[ix(a.index)] = false;
}

bool HousekeepingSchedule::column_idle(int c) const {
  const AgentId le = linear_element(c);
  return service_.in_service(le) && planner_.pending(c).empty() && plan_.net().waiting_on(le) == 0 &&
         !executor_.busy(le) && plan_.predicted().gripper(c) == kNoDisc;
}

void HousekeepingSchedule::run(TimeUs now, const std::function<bool(DiscId)>& has_work) {
  if (!cfg_.housekeeper.enabled) return;
  for (int c = 0; c < cfg_.columns; ++c) {
    if (!column_idle(c)) {
      idle_since_[ix(c)] = kNever;
      continue;
    }
    if (idle_since_[ix(c)] == kNever) idle_since_[ix(c)] = now;
    if (settled_[ix(c)] || now - idle_since_[ix(c)] < from_seconds(cfg_.housekeeper.idle_delay_s)) continue;
    auto move = housekeeper_.propose(c, plan_.predicted(), popularity_(now));
    if (!move || (move->kind == HousekeepingMove::Kind::Relocate && has_work(move->disc))) {
      settled_[ix(c)] = true;
      continue;
    }
    if (move->kind == HousekeepingMove::Kind::Park) {
      const TaskId t = plan_.open(Task{.kind = TaskKind::Park});
      low_level_.move(t, c, move->park_level, now);
    } else {
      const TaskId t = plan_.open(Task{.kind = TaskKind::Relocate, .disc = move->disc});
      Route r{.source = shelf_place(c, move->from_level), .column = c, .to_column = c, .shelf = move->to_level};
      low_level_.expand(t, r, move->disc, now);
    }
    idle_since_[ix(c)] = kNever;
  }
}

TimeUs HousekeepingSchedule::due() const {
  if (!cfg_.housekeeper.enabled) return kNever;
  TimeUs due = kNever;
  for (int c = 0; c < cfg_.columns; ++c) {
    if (settled_[ix(c)] || idle_since_[ix(c)] == kNever) continue;
    due = std::min(due, idle_since_[ix(c)] + from_seconds(cfg_.housekeeper.idle_delay_s));
  }
  return due;
}

}  // namespace mhm::core
