// Reading the store back: the state to restart from, and operator views.
#include <optional>

#include "mhm/store/store.hpp"

namespace mhm::store {

using core::DiscId;
using core::PersistedState;
using core::Place;
using core::PlaceKind;
using core::PlantState;
using core::RequestStatus;

namespace {

bool valid_place(const core::PlantConfig& c, const Place& p) {
  switch (p.kind) {
    case PlaceKind::None:
      return true;
    case PlaceKind::Shelf:
      return p.column >= 0 && p.column < c.columns && p.index >= 0 && p.index < c.column.shelves;
    case PlaceKind::Gripper:
      return p.column >= 0 && p.column < c.columns;
    case PlaceKind::CarouselSlot:
      return p.index >= 0 && p.index < c.carousel.slots;
    case PlaceKind::Player:
      return p.index >= 0 && p.index < c.players();
  }
  return false;
}

std::optional<Place> place_of(std::int64_t kind, std::int64_t column, std::int64_t index) {
  if (kind < 0 || kind > static_cast<int>(PlaceKind::Player)) return std::nullopt;
  return Place{static_cast<PlaceKind>(kind), static_cast<std::int32_t>(column), static_cast<std::int32_t>(index)};
}

RequestStatus request_of(const Statement& q) {
  RequestStatus s;
  s.id = static_cast<core::RequestId>(q.integer(0));
  s.user = q.text(1);
  s.post = static_cast<core::PostId>(q.integer(2));
  s.disc = static_cast<DiscId>(q.integer(3));
  s.state = static_cast<core::RequestState>(q.integer(4));
  s.reason = q.text(5);
  s.player = static_cast<int>(q.integer(6));
  s.accepted_at = q.integer(7);
  s.playing_at = q.integer(8);
  s.changed_at = q.integer(9);
  return s;
}

// Each part of the load: an error text, or nullopt.
using Problem = std::optional<std::string>;

Problem load_discs(Database& db, const core::PlantConfig& cfg, PersistedState& s) {
  Statement q = db.prepare("SELECT disc, kind, col, idx, uncertain FROM discs ORDER BY disc");
  while (q.step()) {
    const auto d = static_cast<DiscId>(q.integer(0));
    const auto p = place_of(q.integer(1), q.integer(2), q.integer(3));
    if (!s.plant.known_disc(d) || !p || !valid_place(cfg, *p))
      return "disc row " + std::to_string(q.integer(0)) + " names an impossible place";
    if (p->kind != PlaceKind::None && s.plant.where(d) != *p) {
      s.plant.put(d, *p);
    }
    if (q.integer(4) != 0) s.uncertain.push_back(d);
  }
  return q.error().empty() ? Problem{} : q.error();
}

Problem load_agents(Database& db, const core::PlantConfig& cfg, PersistedState& s) {
  Statement g = db.prepare("SELECT col, level FROM grippers");
  while (g.step())
    if (g.integer(0) >= 0 && g.integer(0) < cfg.columns)
      s.plant.set_gripper_level(static_cast<int>(g.integer(0)), static_cast<int>(g.integer(1)));
  Statement p = db.prepare("SELECT player, mode FROM players");
  while (p.step()) {
    const auto k = p.integer(0);
    const auto m = p.integer(1);
    if (k < 0 || k >= cfg.players() || m < 0 || m > static_cast<int>(core::PlayerMode::Playing))
      return "player row " + std::to_string(k) + " is impossible";
    s.plant.set_player_mode(static_cast<int>(k), static_cast<core::PlayerMode>(m));
  }
  Statement c = db.prepare("SELECT post, player FROM connections WHERE player >= 0");
  while (c.step()) {
    core::Action connect;
    connect.kind = core::ActionKind::Connect;
    connect.agent = core::switching_matrix();
    connect.post = static_cast<core::PostId>(c.integer(0));
    connect.player = static_cast<int>(c.integer(1));
    if (auto err = s.plant.apply(connect)) return "connection row: " + *err;
  }
  return std::nullopt;
}

Problem load_requests(Database& db, PersistedState& s) {
  Statement q = db.prepare(
      "SELECT id, user, post, disc, state, reason, player, accepted_at, playing_at, changed_at FROM requests"
      " WHERE final=0 ORDER BY id");
  while (q.step()) {
    if (q.integer(4) < 0 || q.integer(4) > static_cast<int>(core::RequestState::Failed))
      return "request " + std::to_string(q.integer(0)) + " has an unknown state";
    s.requests.push_back(request_of(q));
  }
  return q.error().empty() ? Problem{} : q.error();
}

Problem load_users(Database& db, PersistedState& s) {
  Statement q = db.prepare(
      "SELECT user, active, priority, disqualified_until, disqualified_because, attempts FROM users ORDER BY user");
  while (q.step()) {
    core::UserRecord r;
    r.user = q.text(0);
    r.active = static_cast<int>(q.integer(1));
    if (!q.is_null(2)) r.priority = q.real(2);
    r.disqualified_until = q.integer(3);
    r.disqualified_because = q.text(4);
    const auto attempts = q.blob(5);
    r.attempts.assign(attempts.begin(), attempts.end());
    s.users.push_back(std::move(r));
  }
  return q.error().empty() ? Problem{} : q.error();
}

Problem load_statistics(Database& db, const core::PlantConfig& cfg, PersistedState& s) {
  Statement q = db.prepare("SELECT disc, raw FROM statistics ORDER BY disc");
  std::vector<double> raw(static_cast<std::size_t>(cfg.discs), 0.0);
  bool any = false;
  while (q.step()) {
    const auto d = q.integer(0);
    if (d < 0 || d >= cfg.discs) return "statistics row for unknown disc " + std::to_string(d);
    raw[static_cast<std::size_t>(d)] = q.real(1);
    any = true;
  }
  if (any) s.statistics = std::move(raw);
  return std::nullopt;
}

}  // namespace

Loaded Store::load() {
  Statement meta = db_.prepare("SELECT key, value FROM meta");
  PersistedState s;
  s.plant = PlantState::empty(cfg_);
  bool has_state = false;
  while (meta.step()) {
    const std::string key = meta.text(0);
    if (key == "state")
      has_state = true;
    else if (key == "next_request")
      s.next_request = static_cast<core::RequestId>(meta.integer(1));
    else if (key == "next_action")
      s.next_action = static_cast<std::uint64_t>(meta.integer(1));
    else if (key == "statistics_reference")
      s.statistics_reference = meta.integer(1);
    else if (key == "carousel_angle")
      s.plant.set_carousel_angle(meta.real(1));
  }
  if (!has_state) return NoState{};
  for (const Problem& p : {load_discs(db_, cfg_, s), load_agents(db_, cfg_, s), load_requests(db_, s),
                           load_users(db_, s), load_statistics(db_, cfg_, s)})
    if (p) return StoreError{path_ + ": " + *p};
  last_ = s;
  return s;
}

std::optional<RequestStatus> Store::request(core::RequestId id) {
  Statement q = db_.prepare(
      "SELECT id, user, post, disc, state, reason, player, accepted_at, playing_at, changed_at FROM requests"
      " WHERE id=?");
  q.bind(1, static_cast<std::int64_t>(id));
  if (!q.step()) return std::nullopt;
  return request_of(q);
}

std::vector<Place> Store::disc_locations() {
  std::vector<Place> out(static_cast<std::size_t>(cfg_.discs));
  Statement q = db_.prepare("SELECT disc, kind, col, idx FROM discs");
  while (q.step()) {
    const auto d = q.integer(0);
    const auto p = place_of(q.integer(1), q.integer(2), q.integer(3));
    if (d >= 0 && d < cfg_.discs && p) out[static_cast<std::size_t>(d)] = *p;
  }
  return out;
}

}  // namespace mhm::store
