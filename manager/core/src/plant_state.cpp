#include "mhm/core/plant_state.hpp"

#include <cmath>

#include "mhm/core/timing.hpp"

namespace mhm::core {

namespace {
constexpr double kAlignToleranceDeg = 0.5;
std::size_t ix(int i) { return static_cast<std::size_t>(i); }
}  // namespace

PlantState PlantState::empty(const PlantConfig& cfg) {
  PlantState s;
  s.columns_ = cfg.columns;
  s.shelves_ = cfg.column.shelves;
  s.players_per_column_ = cfg.players_per_column();
  s.carousel_level_ = cfg.column.carousel_level;
  s.player_levels_ = cfg.column.player_levels;
  for (int c = 0; c < cfg.columns; ++c) s.column_angle_.push_back(cfg.column_angle_deg(c));
  for (int k = 0; k < cfg.carousel.slots; ++k) s.slot_angle_.push_back(cfg.slot_angle_deg(k));
  s.shelf_.assign(ix(cfg.shelves()), kNoDisc);
  s.gripper_.assign(ix(cfg.columns), kNoDisc);
  s.gripper_level_.assign(ix(cfg.columns), 0);
  s.slot_.assign(ix(cfg.carousel.slots), kNoDisc);
  s.player_disc_.assign(ix(cfg.players()), kNoDisc);
  s.player_mode_.assign(ix(cfg.players()), PlayerMode::Empty);
  s.post_player_.assign(ix(cfg.posts), -1);
  s.where_.assign(ix(cfg.discs), Place{});
  return s;
}

PlantState PlantState::initial(const PlantConfig& cfg) {
  PlantState s = empty(cfg);
  for (DiscId d = 0; d < cfg.discs; ++d) s.put(d, shelf_place(d % cfg.columns, d / cfg.columns));
  return s;
}

std::size_t PlantState::shelf_index(int column, int level) const { return ix(column * shelves_ + level); }

DiscId PlantState::shelf(int column, int level) const {
  if (column < 0 || column >= columns_ || level < 0 || level >= shelves_) return kNoDisc;
  return shelf_[shelf_index(column, level)];
}

int PlantState::post_player(PostId post) const {
  if (post < 0 || post >= posts()) return -1;
  return post_player_[ix(post)];
}

int PlantState::aligned_slot(int column) const {
  if (column < 0 || column >= columns_) return -1;
  for (int k = 0; k < slots(); ++k) {
    const double delta = PlantGeometry::angle_delta(column_angle_[ix(column)], slot_angle_[ix(k)] + carousel_angle_);
    if (std::abs(delta) < kAlignToleranceDeg) return k;
  }
  return -1;
}

DiscId* PlantState::at(const Place& p) {
  switch (p.kind) {
    case PlaceKind::Shelf:
      return &shelf_[shelf_index(p.column, p.index)];
    case PlaceKind::Gripper:
      return &gripper_[ix(p.column)];
    case PlaceKind::CarouselSlot:
      return &slot_[ix(p.index)];
    case PlaceKind::Player:
      return &player_disc_[ix(p.index)];
    case PlaceKind::None:
      break;
  }
  return nullptr;
}

void PlantState::put(DiscId d, Place p) {
  if (!known_disc(d)) return;
  Place& old = where_[ix(d)];
  if (DiscId* o = at(old); o != nullptr && *o == d) *o = kNoDisc;
  if (DiscId* n = at(p); n != nullptr) {
    if (known_disc(*n) && *n != d) where_[ix(*n)] = Place{};  // displaced by reconciliation
    *n = d;
  }
  old = p;
}

void PlantState::set_gripper_level(int column, int level) { gripper_level_[ix(column)] = level; }

namespace {

bool valid_place(const PlantState& s, const Place& p) {
  switch (p.kind) {
    case PlaceKind::Shelf:
      return p.column >= 0 && p.column < s.columns() && p.index >= 0 && p.index < s.shelves_per_column();
    case PlaceKind::Gripper:
      return p.column >= 0 && p.column < s.columns();
    case PlaceKind::CarouselSlot:
      return p.index >= 0 && p.index < s.slots();
    case PlaceKind::Player:
      return p.index >= 0 && p.index < s.players();
    case PlaceKind::None:
      return false;
  }
  return false;
}

}  // namespace

std::optional<std::string> PlantState::reachable(int column, const Place& p) const {
  int level = 0;
  switch (p.kind) {
    case PlaceKind::Shelf:
      if (p.column != column) return "shelf of another column";
      level = p.index;
      break;
    case PlaceKind::Player:
      if (p.index / players_per_column_ != column) return "player of another column";
      level = player_levels_[ix(p.index % players_per_column_)];
      break;
    case PlaceKind::CarouselSlot:
      if (aligned_slot(column) != p.index) return "carousel slot not aligned with the column";
      level = carousel_level_;
      break;
    default:
      return "not a place a gripper reaches";
  }
  if (gripper_level_[ix(column)] != level)
    return "gripper at level " + std::to_string(gripper_level_[ix(column)]) + ", " + to_string(p) + " is at level " +
           std::to_string(level);
  return std::nullopt;
}

void PlantState::mirror(const Action& a) {
  const int c = a.agent.index;
  switch (a.kind) {
    case ActionKind::Pick: {
      if (a.agent.kind != AgentKind::LinearElement || c < 0 || c >= columns_ || !valid_place(*this, a.place)) return;
      // The disc the report names, else what this picture had there.
      const DiscId d = known_disc(a.disc) ? a.disc : *at(a.place);
      if (!known_disc(d)) return;
      if (a.place.kind == PlaceKind::Player) player_mode_[ix(a.place.index)] = PlayerMode::Empty;
      if (DiscId* source = at(a.place); *source != d && known_disc(*source))
        put(*source, Place{});  // stale: it is empty
      put(d, gripper_place(c));
      return;
    }
    case ActionKind::Place: {
      if (a.agent.kind != AgentKind::LinearElement || c < 0 || c >= columns_ || !valid_place(*this, a.place)) return;
      const DiscId d = known_disc(a.disc) ? a.disc : gripper_[ix(c)];
      if (!known_disc(d)) return;
      put(d, a.place);
      if (a.place.kind == PlaceKind::Player) player_mode_[ix(a.place.index)] = PlayerMode::Tray;
      return;
    }
    case ActionKind::Load:
    case ActionKind::Play:
    case ActionKind::Eject:
      if (a.agent.kind != AgentKind::Player || c < 0 || c >= players()) return;
      player_mode_[ix(c)] = a.kind == ActionKind::Load   ? PlayerMode::Loaded
                            : a.kind == ActionKind::Play ? PlayerMode::Playing
                                                         : PlayerMode::Tray;
      return;
    default:
      (void)apply(a);
      return;  // moves, rotations, connections: no container to disagree on
  }
}

std::optional<std::string> PlantState::apply(const Action& a) {
  const int c = a.agent.index;
  switch (a.kind) {
    case ActionKind::Move:
      if (a.agent.kind != AgentKind::LinearElement || c < 0 || c >= columns_) return "move by a non-gripper";
      gripper_level_[ix(c)] = a.level;
      return std::nullopt;
    case ActionKind::Pick: {
      if (a.agent.kind != AgentKind::LinearElement || c < 0 || c >= columns_) return "pick by a non-gripper";
      if (!valid_place(*this, a.place)) return "pick from an invalid place";
      if (gripper_[ix(c)] != kNoDisc) return "pick with a full gripper";
      if (auto why = reachable(c, a.place)) return "pick: " + *why;
      if (a.place.kind == PlaceKind::Player && player_mode_[ix(a.place.index)] != PlayerMode::Tray)
        return "pick from a player whose disc is not ejected";
      const DiscId d = *at(a.place);
      if (d == kNoDisc) return "pick from an empty " + to_string(a.place);
      put(d, gripper_place(c));
      if (a.place.kind == PlaceKind::Player) player_mode_[ix(a.place.index)] = PlayerMode::Empty;
      return std::nullopt;
    }
    case ActionKind::Place: {
      if (a.agent.kind != AgentKind::LinearElement || c < 0 || c >= columns_) return "place by a non-gripper";
      if (!valid_place(*this, a.place)) return "place into an invalid place";
      const DiscId d = gripper_[ix(c)];
      if (d == kNoDisc) return "place with an empty gripper";
      if (*at(a.place) != kNoDisc) return "place into an occupied " + to_string(a.place);
      if (auto why = reachable(c, a.place)) return "place: " + *why;
      if (a.place.kind == PlaceKind::Player && player_mode_[ix(a.place.index)] != PlayerMode::Empty)
        return "place into a busy player";
      put(d, a.place);
      if (a.place.kind == PlaceKind::Player) player_mode_[ix(a.place.index)] = PlayerMode::Tray;
      return std::nullopt;
    }
    case ActionKind::Rotate:
      if (a.agent.kind != AgentKind::Carousel) return "rotate by a non-carousel";
      carousel_angle_ = a.angle_deg;
      return std::nullopt;
    case ActionKind::Load:
    case ActionKind::Play:
    case ActionKind::Eject: {
      if (a.agent.kind != AgentKind::Player || c < 0 || c >= players()) return "player action by a non-player";
      PlayerMode& m = player_mode_[ix(c)];
      if (a.kind == ActionKind::Load) {
        if (m != PlayerMode::Tray) return "load with no disc on the tray";
        m = PlayerMode::Loaded;
      } else if (a.kind == ActionKind::Play) {
        if (m != PlayerMode::Loaded) return "play with no disc loaded";
        m = PlayerMode::Playing;
      } else {
        if (m != PlayerMode::Loaded && m != PlayerMode::Playing) return "eject with no disc loaded";
        m = PlayerMode::Tray;
      }
      return std::nullopt;
    }
    case ActionKind::Connect:
    case ActionKind::Disconnect: {
      if (a.agent.kind != AgentKind::SwitchingMatrix) return "connect by a non-matrix";
      if (a.post < 0 || a.post >= posts() || a.player < 0 || a.player >= players())
        return "connect with an unknown post or player";
      int& pp = post_player_[ix(a.post)];
      if (a.kind == ActionKind::Connect) {
        if (pp != -1) return "post already connected";
        pp = a.player;
      } else {
        if (pp != a.player) return "disconnect of a post not connected to that player";
        pp = -1;
      }
      return std::nullopt;
    }
  }
  return "unknown action kind";
}

const char* to_string(PlayerMode m) {
  switch (m) {
    case PlayerMode::Empty:
      return "empty";
    case PlayerMode::Tray:
      return "tray";
    case PlayerMode::Loaded:
      return "loaded";
    case PlayerMode::Playing:
      return "playing";
  }
  return "unknown";
}

}  // namespace mhm::core
