#include "mhm/core/low_level_planner.hpp"

#include "mhm/core/manager.hpp"

namespace mhm::core {

namespace {

std::size_t ix(int i) { return static_cast<std::size_t>(i); }

Action make(ActionKind k, AgentId agent) {
  Action a;
  a.kind = k;
  a.agent = agent;
  return a;
}

}  // namespace

LowLevelPlanner::LowLevelPlanner(const PlantConfig& cfg, const TimingModel& timing, Plan& plan, ManagerOutputs& out)
    : cfg_(cfg),
      timing_(timing),
      plan_(plan),
      out_(out),
      matrix_post_(ix(cfg.posts), 0),
      matrix_player_(ix(cfg.players()), 0) {}

NodeId LowLevelPlanner::add(TaskId t, const Action& a, std::vector<NodeId> after, std::vector<AgentId> chains,
                            TimeUs now) {
  const Added added = plan_.add(t, a, after, std::move(chains));
  if (const auto& err = added.refused) {
    // A planner bug: the predicted state refuses the plan. Say it loudly;
    // the device will refuse too and the fault path recovers.
    out_.note(now, "planner inconsistency on " + to_string(a.agent) + " " + to_string(a.kind) + ": " + *err);
  }
  return added.id;
}

NodeId LowLevelPlanner::move(TaskId t, int column, int level, TimeUs now) {
  Action a = make(ActionKind::Move, linear_element(column));
  a.level = level;
  a.estimate = timing_.move(plan_.predicted().gripper_level(column), level);
  return add(t, a, {}, {a.agent}, now);
}

NodeId LowLevelPlanner::rotate(TaskId t, double angle, TimeUs now) {
  Action a = make(ActionKind::Rotate, carousel());
  a.angle_deg = angle;
  a.estimate = timing_.rotate(plan_.predicted().carousel_angle(), angle);
  return add(t, a, {}, {a.agent}, now);
}

NodeId LowLevelPlanner::hand(TaskId t, ActionKind k, int column, Place place, DiscId d, std::vector<NodeId> after,
                             TimeUs now) {
  Action a = make(k, linear_element(column));
  a.place = place;
  a.disc = d;
  a.level = place.kind == PlaceKind::Shelf    ? place.index
            : place.kind == PlaceKind::Player ? cfg_.player_level(place.index)
                                              : cfg_.column.carousel_level;
  a.estimate = k == ActionKind::Pick ? timing_.pick() : timing_.place();
  std::vector<AgentId> chains{a.agent};
  if (place.kind == PlaceKind::CarouselSlot) chains.push_back(carousel());
  return add(t, a, std::move(after), std::move(chains), now);
}

NodeId LowLevelPlanner::player_action(TaskId t, ActionKind k, int p, DiscId d, std::vector<NodeId> after, TimeUs now) {
  Action a = make(k, player(p));
  a.player = p;
  a.disc = d;
  a.estimate = k == ActionKind::Load ? timing_.load() : k == ActionKind::Eject ? timing_.eject() : timing_.play();
  return add(t, a, std::move(after), {a.agent}, now);
}

NodeId LowLevelPlanner::switching(TaskId t, ActionKind k, PostId post, int p, std::vector<NodeId> after, TimeUs now) {
  Action a = make(k, switching_matrix());
  a.post = post;
  a.player = p;
  a.estimate = timing_.connect();
  for (NodeId prior : {matrix_post_[ix(post)], matrix_player_[ix(p)]})
    if (prior != 0 && plan_.net().find(prior) != nullptr) after.push_back(prior);
  const NodeId id = add(t, a, std::move(after), {}, now);
  matrix_post_[ix(post)] = id;
  matrix_player_[ix(p)] = id;
  return id;
}

bool LowLevelPlanner::switching_pending(PostId post) const {
  const NodeId last = matrix_post_[ix(post)];
  return last != 0 && plan_.net().find(last) != nullptr;
}

void LowLevelPlanner::expand(TaskId t, const Route& r, DiscId d, TimeUs now) {
  const int a = r.column;
  const int cl = cfg_.column.carousel_level;
  switch (r.source.kind) {
    case PlaceKind::Shelf:
      move(t, a, r.source.index, now);
      hand(t, ActionKind::Pick, a, r.source, d, {}, now);
      break;
    case PlaceKind::Player: {
      move(t, a, cfg_.player_level(r.source.index), now);
      std::vector<NodeId> after;
      if (NodeId ej = plan_.net().last_on(player(r.source.index)); ej != 0) after.push_back(ej);
      hand(t, ActionKind::Pick, a, r.source, d, after, now);
      break;
    }
    case PlaceKind::CarouselSlot: {
      const NodeId rot = rotate(t, timing_.geometry().port_angle_deg(r.source.index, a), now);
      move(t, a, cl, now);
      hand(t, ActionKind::Pick, a, r.source, d, {rot}, now);
      break;
    }
    case PlaceKind::Gripper:
    case PlaceKind::None:
      break;
  }
  int b = a;
  if (r.to_column != a) {
    // The carousel hand-off: an empty slot aligned with column a, place,
    // rotate it to column b, pick. Gripper b travels meanwhile.
    b = r.to_column;
    const NodeId rot1 = rotate(t, timing_.geometry().port_angle_deg(r.slot, a), now);
    move(t, a, cl, now);
    hand(t, ActionKind::Place, a, slot_place(r.slot), d, {rot1}, now);
    const NodeId rot2 = rotate(t, timing_.geometry().port_angle_deg(r.slot, b), now);
    move(t, b, cl, now);
    hand(t, ActionKind::Pick, b, slot_place(r.slot), d, {rot2}, now);
  }
  if (r.player >= 0) {
    move(t, b, cfg_.player_level(r.player), now);
    const NodeId placed = hand(t, ActionKind::Place, b, player_place(b, r.player), d, {}, now);
    if (plan_.task(t)->kind == TaskKind::Prefetch) {
      player_action(t, ActionKind::Load, r.player, d, {placed}, now);
      return;
    }
    finish_delivery(t, r.player, d, PlayerMode::Tray, placed, now);
  } else {
    move(t, b, r.shelf, now);
    hand(t, ActionKind::Place, b, shelf_place(b, r.shelf), d, {}, now);
  }
}

void LowLevelPlanner::finish_delivery(TaskId t, int p, DiscId d, PlayerMode mode, NodeId after_place, TimeUs now) {
  Task& task = *plan_.task(t);
  std::vector<NodeId> placed;
  if (after_place != 0 && plan_.net().find(after_place) != nullptr) placed.push_back(after_place);
  std::vector<NodeId> loaded;
  if (mode == PlayerMode::Tray) loaded.push_back(player_action(t, ActionKind::Load, p, d, placed, now));
  if (mode != PlayerMode::Playing) {
    player_action(t, ActionKind::Play, p, d, loaded, now);
    ++task.to_play;
  }
  if (plan_.predicted().post_player(task.post) != p) {
    const NodeId connect = switching(t, ActionKind::Connect, task.post, p, placed, now);
    plan_.task(t)->connect = connect;
    ++plan_.task(t)->to_play;
  }
}

}  // namespace mhm::core
