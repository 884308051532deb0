#include "mhm/core/prefetcher.hpp"

#include <cmath>

namespace mhm::core {

namespace {
// The load estimate follows the last ten minutes or so: long enough to
// average a few requests per column, short enough to see a rush coming.
constexpr double kLoadWindowS = 600.0;
std::size_t ix(int i) { return static_cast<std::size_t>(i); }
}  // namespace

Prefetcher::Prefetcher(const PlantConfig& cfg, Plan& plan, LowLevelPlanner& low_level, const AgentService& service,
                       Planning planning)
    : cfg_(cfg),
      plan_(plan),
      low_level_(low_level),
      service_(service),
      planning_(std::move(planning)),
      book_(cfg.hints, cfg.discs, cfg.posts),
      recent_(ix(cfg.columns), 0.0),
      recent_at_(ix(cfg.columns), 0) {
  // A request costs its column a delivery and a return, each a pick and a
  // place and about two carries between mid-column and the players.
  const TimingModel timing(cfg);
  const int mid = cfg.column.shelves / 2;
  const int top = cfg.column.player_levels.front();
  work_per_request_s_ = 2.0 * to_seconds(timing.pick() + timing.place() + 2 * timing.move(mid, top));
}

double Prefetcher::load(int column, TimeUs now) const {
  const double age_s = to_seconds(now - recent_at_[ix(column)]);
  const double count = recent_[ix(column)] * std::exp(-age_s / kLoadWindowS);
  return count / kLoadWindowS * work_per_request_s_;
}

bool Prefetcher::player_free(int p) const {
  return service_.in_service(player(p)) && plan_.predicted().player_mode(p) == PlayerMode::Empty &&
         plan_.predicted().player_disc(p) == kNoDisc && !plan_.player_has_work(p, cfg_.column_of_player(p));
}

// The free player nearest the shelves (the players sit above them), if the column keeps its
// reserve of free players besides it.
int Prefetcher::free_player(int column) const {
  const int ppc = cfg_.players_per_column();
  int free = 0;
  int best = -1;
  for (int i = 0; i < ppc; ++i) {
    const int p = column * ppc + i;
    if (!player_free(p)) continue;
    ++free;
    if (best < 0 || cfg_.player_level(p) < cfg_.player_level(best)) best = p;
  }
  return free > cfg_.hints.reserve_players ? best : -1;
}

bool Prefetcher::picked(const Prefetch& p) const {
  for (NodeId id : plan_.net().nodes_of(p.task)) {
    const NetNode* n = plan_.net().find(id);
    if (n != nullptr && n->action.kind == ActionKind::Pick) return n->state == NodeState::Sent;
  }
  return true;  // its pick is done
}

void Prefetcher::step(TimeUs now) {
  yield(now);
  const bool broken = forget_broken();
  send_unwanted_home(now);
  if (broken) planning_.send_home(now);
  if (cfg_.hints.enabled) fetch(now);
}

bool Prefetcher::forget_broken() {
  bool any = false;
  for (const Prefetch& p : book_.prefetches()) {
    if (in_flight(p) || plan_.predicted().player_disc(p.player) == p.disc) continue;
    book_.called_off(p.disc, plan_.predicted().where(p.disc).kind != PlaceKind::Shelf);
    any = true;
  }
  return any;
}

// A real request waits for the gripper: a fetch whose disc is still on its
// shelf stops after the action in flight.
void Prefetcher::yield(TimeUs now) {
  (void)now;
  for (const Prefetch& p : book_.prefetches()) {
    if (!in_flight(p) || picked(p) || !planning_.deliveries_waiting(cfg_.column_of_player(p.player))) continue;
    plan_.withdraw(p.task);
    book_.called_off(p.disc, false);
  }
}

void Prefetcher::send_unwanted_home(TimeUs now) {
  bool any = false;
  for (const Prefetch& p : book_.unwanted(now)) {
    if (in_flight(p) || !planning_.column_idle(cfg_.column_of_player(p.player))) continue;
    if (!service_.in_service(player(p.player))) continue;
    book_.sent_home(p.disc);
    any = true;
  }
  if (any) planning_.send_home(now);
}

void Prefetcher::fetch(TimeUs now) {
  for (const Hint& h : book_.wanted(now)) {
    if (!planning_.disc_free(h.disc)) continue;
    const Place w = plan_.predicted().where(h.disc);
    if (w.kind != PlaceKind::Shelf || !planning_.column_idle(w.column)) continue;
    if (load(w.column, now) >= cfg_.hints.max_load) continue;
    const int p = free_player(w.column);
    if (p < 0) continue;
    const TaskId t = plan_.open(Task{.kind = TaskKind::Prefetch, .disc = h.disc, .player = p});
    const Route r{.source = w, .column = w.column, .to_column = w.column, .player = p};
    low_level_.expand(t, r, h.disc, now);
    book_.fetching(Prefetch{h.disc, t, p, now});
  }
}

std::optional<TaskId> Prefetcher::take_over(DiscId d, RequestId r, PostId post, int& player_out, TimeUs now) {
  const Place w = plan_.predicted().where(d);
  const int column = w.kind == PlaceKind::Player ? cfg_.column_of_player(w.index) : w.column;
  if (column >= 0) {
    const double age_s = to_seconds(now - recent_at_[ix(column)]);
    recent_[ix(column)] = recent_[ix(column)] * std::exp(-age_s / kLoadWindowS) + 1.0;
    recent_at_[ix(column)] = now;
  }
  const std::optional<Prefetch> taken = book_.on_request(d, now);
  if (!taken) return std::nullopt;
  const Prefetch p = *taken;
  Task* task = plan_.task(p.task);
  if (task != nullptr && !task->started) {
    plan_.take_back(p.task);  // nothing moved: the usual plan is as good
    return std::nullopt;
  }
  player_out = p.player;
  if (task != nullptr) {
    // In flight: the same task goes on as the request's delivery, its load
    // (still in the net) followed by play and connect.
    NodeId place = 0;
    for (NodeId id : plan_.net().nodes_of(p.task)) {
      const NetNode* n = plan_.net().find(id);
      if (n != nullptr && n->action.kind == ActionKind::Place) place = id;
    }
    task->kind = TaskKind::Deliver;
    task->request = r;
    task->post = post;
    low_level_.finish_delivery(p.task, p.player, d, PlayerMode::Loaded, place, now);
    return p.task;
  }
  const PlayerMode mode = plan_.predicted().player_mode(p.player);
  if (plan_.predicted().player_disc(p.player) != d || mode == PlayerMode::Empty) return std::nullopt;
  const TaskId t = plan_.open(
      Task{.kind = TaskKind::Deliver, .request = r, .disc = d, .player = p.player, .post = post, .started = true});
  low_level_.finish_delivery(t, p.player, d, mode, 0, now);
  return t;
}

std::string Prefetcher::outcome(DiscId d) const {
  if (const Prefetch* p = book_.prefetch(d))
    return "hint accepted: disc " + std::to_string(d) + " is fetched ahead to player " + std::to_string(p->player);
  if (!cfg_.hints.enabled) return "hint accepted: noted (hints are not acted on in this plant)";
  return "hint accepted: noted (disc " + std::to_string(d) +
         " is not fetched ahead now: its column is busy, no player is free beyond the reserve, or it is in use)";
}

}  // namespace mhm::core
