#include "mhm/core/route_estimator.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace mhm::core {

namespace {

std::size_t ix(int i) { return static_cast<std::size_t>(i); }

}  // namespace

RouteEstimator::RouteEstimator(const PlantConfig& cfg, const TimingModel& timing, const Plan& plan,
                               const AgentService& service, const FaultPolicy& faults, const Housekeeper& housekeeper,
                               std::function<const std::vector<double>&(TimeUs)> popularity)
    : cfg_(cfg),
      timing_(timing),
      plan_(plan),
      service_(service),
      faults_(faults),
      housekeeper_(housekeeper),
      popularity_(std::move(popularity)) {}

bool RouteEstimator::player_free(int p) const {
  return service_.in_service(player(p)) && plan_.predicted().player_mode(p) == PlayerMode::Empty &&
         plan_.predicted().player_disc(p) == kNoDisc;
}

// The nearest free player of a column to a level, -1 when none.
int RouteEstimator::nearest_free_player(int column, int from_level) const {
  int best = -1;
  int best_d = std::numeric_limits<int>::max();
  const int ppc = cfg_.players_per_column();
  for (int i = 0; i < ppc; ++i) {
    const int p = column * ppc + i;
    if (!player_free(p)) continue;
    const int d = std::abs(cfg_.player_level(p) - from_level);
    if (d < best_d) best = p, best_d = d;
  }
  return best;
}

// A column can take a disc from elsewhere only if it keeps a shelf for it
// once every disc now out on its players is back.
bool RouteEstimator::has_spare_shelf(int column) const {
  int free_shelves = 0;
  for (int l = 0; l < cfg_.column.shelves; ++l)
    if (plan_.predicted().shelf(column, l) == kNoDisc) ++free_shelves;
  int out_discs = plan_.predicted().gripper(column) != kNoDisc ? 1 : 0;
  const int ppc = cfg_.players_per_column();
  for (int i = 0; i < ppc; ++i)
    if (plan_.predicted().player_disc(column * ppc + i) != kNoDisc) ++out_discs;
  return free_shelves > out_discs;
}

const std::vector<RouteEstimator::Intake>& RouteEstimator::intake() const {
  if (intake_plan_ == plan_.version() && intake_service_ == service_.version()) return intake_cache_;
  intake_cache_.assign(ix(cfg_.columns), Intake{});
  for (int b = 0; b < cfg_.columns; ++b) {
    if (!service_.in_service(linear_element(b)) || plan_.predicted().gripper(b) != kNoDisc) continue;
    intake_cache_[ix(b)] = {nearest_free_player(b, cfg_.column.carousel_level), has_spare_shelf(b)};
  }
  intake_plan_ = plan_.version();
  intake_service_ = service_.version();
  return intake_cache_;
}

int RouteEstimator::empty_slot_nearest(int column) const {
  int best = -1;
  TimeUs best_t = kNever;
  for (int k = 0; k < plan_.predicted().slots(); ++k) {
    if (plan_.predicted().slot(k) != kNoDisc) continue;
    const TimeUs t = timing_.rotate(plan_.predicted().carousel_angle(), timing_.geometry().port_angle_deg(k, column));
    if (t < best_t) best = k, best_t = t;
  }
  return best;
}

// Seconds for gripper `column`, from its predicted level, to hold the disc at `src`.
// Sets `at_level` to where it then is.
double RouteEstimator::acquire_s(int column, const Place& src, int& at_level) const {
  const int g = plan_.predicted().gripper_level(column);
  const int cl = cfg_.column.carousel_level;
  switch (src.kind) {
    case PlaceKind::Shelf:
      at_level = src.index;
      return to_seconds(timing_.move(g, src.index) + timing_.pick());
    case PlaceKind::Player:
      at_level = cfg_.player_level(src.index);
      return to_seconds(timing_.move(g, at_level) + timing_.pick());
    case PlaceKind::CarouselSlot: {
      at_level = cl;
      const TimeUs rot =
          timing_.rotate(plan_.predicted().carousel_angle(), timing_.geometry().port_angle_deg(src.index, column));
      return to_seconds(std::max(rot, timing_.move(g, cl)) + timing_.pick());
    }
    case PlaceKind::Gripper:
    case PlaceKind::None:
      break;
  }
  at_level = g;
  return 0.0;
}

// The remaining seconds of a route after acquisition, ending at a player or shelf.
void RouteEstimator::finish_estimate(Route& r, double acquired_s, int level) const {
  const int cl = cfg_.column.carousel_level;
  double t = acquired_s;
  if (r.to_column != r.column) {
    const TimeUs rot1 =
        timing_.rotate(plan_.predicted().carousel_angle(), timing_.geometry().port_angle_deg(r.slot, r.column));
    t = std::max(t + to_seconds(timing_.move(level, cl)), to_seconds(rot1)) + to_seconds(timing_.place());
    t += to_seconds(timing_.rotate(timing_.geometry().port_angle_deg(r.slot, r.column),
                                   timing_.geometry().port_angle_deg(r.slot, r.to_column)));
    const TimeUs approach = timing_.move(plan_.predicted().gripper_level(r.to_column), cl);
    t = std::max(t, to_seconds(approach)) + to_seconds(timing_.pick());
    level = cl;
  }
  const int dest = r.player >= 0 ? cfg_.player_level(r.player) : r.shelf;
  t += to_seconds(timing_.move(level, dest) + timing_.place());
  if (r.player >= 0) t += to_seconds(timing_.load());
  r.estimate_s = t;
}

bool RouteEstimator::gripper_can_carry(int column, DiscId d) const {
  const DiscId held = plan_.predicted().gripper(column);
  return service_.in_service(linear_element(column)) && (held == kNoDisc || held == d);
}

// The column whose gripper can acquire the disc, -1 if none can now.
int RouteEstimator::acquiring_column(DiscId d, int preferred) const {
  const Place w = plan_.predicted().where(d);
  switch (w.kind) {
    case PlaceKind::Shelf:
    case PlaceKind::Gripper:
      return w.column;
    case PlaceKind::Player:
      return cfg_.column_of_player(w.index);
    case PlaceKind::CarouselSlot:
      return service_.in_service(carousel()) ? preferred : -1;
    case PlaceKind::None:
      break;
  }
  return -1;
}

std::optional<Route> RouteEstimator::route_deliver(const MacroAction& m) const {
  const DiscId d = m.disc;
  if (faults_.uncertain(d)) return std::nullopt;
  const Place src = plan_.predicted().where(d);
  if (src.kind == PlaceKind::Player || src.kind == PlaceKind::None) return std::nullopt;  // in transit
  const int a = acquiring_column(d, m.column);
  if (a != m.column || !gripper_can_carry(a, d)) return std::nullopt;
  if (!service_.in_service(switching_matrix())) return std::nullopt;
  int level = 0;
  const double acquired = acquire_s(a, src, level);
  Route r{.source = src, .column = a, .to_column = a};
  if (const int p = nearest_free_player(a, level); p >= 0) {
    r.player = p;
    finish_estimate(r, acquired, level);
    return r;
  }
  // No free player in the disc's column: one in another column, through the carousel.
  if (!service_.in_service(carousel()) || src.kind == PlaceKind::CarouselSlot) return std::nullopt;
  const int slot = empty_slot_nearest(a);
  if (slot < 0) return std::nullopt;
  std::optional<Route> best;
  const std::vector<Intake>& intakes = intake();
  for (int b = 0; b < cfg_.columns; ++b) {
    if (b == a) continue;
    const int p = intakes[ix(b)].player;
    if (p < 0 || !intakes[ix(b)].spare) continue;
    Route cand{.source = src, .column = a, .to_column = b, .player = p, .slot = slot};
    finish_estimate(cand, acquired, level);
    if (!best || cand.estimate_s < best->estimate_s) best = cand;
  }
  return best;
}

// Return (player -> shelf) and Stow (gripper or slot -> shelf) in the macro's column.
std::optional<Route> RouteEstimator::route_home(const MacroAction& m, TimeUs now) {
  const DiscId d = m.disc;
  const Place src = plan_.predicted().where(d);
  const int c = m.column;
  if (!gripper_can_carry(c, d)) return std::nullopt;
  if (m.kind == MacroKind::Return) {
    if (src.kind != PlaceKind::Player || src.index != m.player ||
        plan_.predicted().player_mode(m.player) != PlayerMode::Tray)
      return std::nullopt;
  } else if (src.kind == PlaceKind::CarouselSlot) {
    if (!service_.in_service(carousel())) return std::nullopt;
  } else if (src.kind != PlaceKind::Gripper || src.column != c) {
    return std::nullopt;
  }
  const int shelf = housekeeper_.return_shelf(c, d, plan_.predicted(), popularity_(now));
  if (shelf < 0) return std::nullopt;
  int level = 0;
  const double acquired = acquire_s(c, src, level);
  Route r{.source = src, .column = c, .to_column = c, .shelf = shelf};
  finish_estimate(r, acquired, level);
  return r;
}

std::optional<Route> RouteEstimator::route(const MacroAction& m, TimeUs now) {
  if (m.kind == MacroKind::Deliver) return route_deliver(m);
  return route_home(m, now);
}

int RouteEstimator::first_column_in_service() const {
  for (int c = 0; c < cfg_.columns; ++c)
    if (service_.in_service(linear_element(c))) return c;
  return -1;
}

}  // namespace mhm::core
