#include "mhm/core/homing.hpp"

#include "mhm/core/hint_book.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/core/request_book.hpp"

namespace mhm::core {

Homing::Homing(const PlantConfig& cfg, ManagerOutputs& out, HighLevelPlanner& planner, Plan& plan,
               LowLevelPlanner& low_level, const RouteEstimator& routes, const FaultPolicy& faults,
               const HintBook* hints)
    : cfg_(cfg),
      out_(out),
      planner_(planner),
      plan_(plan),
      low_level_(low_level),
      routes_(routes),
      faults_(faults),
      hints_(hints) {}

void Homing::stop_playing(DiscId d, int p, PostId post, TimeUs now) {
  const TaskId t = plan_.open(Task{.kind = TaskKind::Stop});
  low_level_.switching(t, ActionKind::Disconnect, post, p, {}, now);
  low_level_.player_action(t, ActionKind::Eject, p, d, {}, now);
  add_return(d, p, now);
}

void Homing::add_return(DiscId d, int p, TimeUs now) {
  MacroAction m;
  m.id = planner_.new_id();
  m.kind = MacroKind::Return;
  m.column = cfg_.column_of_player(p);
  m.disc = d;
  m.player = p;
  m.created = now;
  planner_.add(m);
}

bool Homing::has_work(DiscId d, const RequestBook& requests) const {
  if (requests.brings_to_listener(d)) return true;
  if (hints_ != nullptr && hints_->holds(d)) return true;  // fetched ahead: parked for a request
  for (const auto& [id, n] : plan_.net().nodes())
    if (n.action.disc == d) return true;
  for (int c = 0; c < cfg_.columns; ++c)
    for (const auto& m : planner_.pending(c))
      if (m.disc == d && m.kind != MacroKind::Deliver) return true;
  return false;
}

void Homing::recover(const RequestBook& requests, TimeUs now) {
  const PlantState& predicted = plan_.predicted();
  for (DiscId d = 0; d < predicted.discs(); ++d) {
    const Place w = predicted.where(d);
    if (w.kind == PlaceKind::Shelf || w.kind == PlaceKind::None || faults_.uncertain(d)) continue;
    if (has_work(d, requests)) continue;
    out_.note(now, "recovering disc " + std::to_string(d) + " from " + to_string(w));
    if (w.kind == PlaceKind::Player) {
      if (plan_.player_has_work(w.index, cfg_.column_of_player(w.index))) continue;
      const PlayerMode mode = predicted.player_mode(w.index);
      if (mode == PlayerMode::Loaded || mode == PlayerMode::Playing) {
        const TaskId t = plan_.open(Task{.kind = TaskKind::Stop});
        low_level_.player_action(t, ActionKind::Eject, w.index, d, {}, now);
      }
      add_return(d, w.index, now);
      continue;
    }
    MacroAction m;
    m.id = planner_.new_id();
    m.disc = d;
    m.created = now;
    m.kind = MacroKind::Stow;
    m.column = w.kind == PlaceKind::Gripper ? w.column : routes_.first_column_in_service();
    if (m.column < 0) continue;
    planner_.add(m);
  }
  for (PostId q = 0; q < predicted.posts(); ++q) {
    const int p = predicted.post_player(q);
    if (p < 0 || requests.keeps_post(q, p) || low_level_.switching_pending(q)) continue;
    const TaskId t = plan_.open(Task{.kind = TaskKind::Stop});
    low_level_.switching(t, ActionKind::Disconnect, q, p, {}, now);
  }
}

}  // namespace mhm::core
