#include "mhm/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace mhm::sim {

using core::RequestState;
using core::TimeUs;

namespace {
// A wakeup the manager did not move after its tick is retried this much later
// instead of spinning at one instant.
constexpr TimeUs kRetickUs = 1000;
constexpr int kResampleTries = 1000;
constexpr int kPostTries = 3;
constexpr std::size_t kRefusalExamples = 5;
// After the measured part: how long the last listeners may take, and then
// how long the plant gets to put every disc back.
constexpr double kRestCapHours = 24.0;
constexpr double kSettleS = 1800.0;
std::size_t ix(int i) { return static_cast<std::size_t>(i); }
}  // namespace

struct Simulation::Listener {
  core::RequestId id{0};
  Arrival arrival;
  DiscId disc{core::kNoDisc};
  int post{-1};
  TimeUs playing_at{-1};
  EventId give_up_event{0};
  BoundRequest bound;
};

std::variant<SimSetup, std::string> make_setup(const core::PlantConfig& plant, const Workload& w,
                                               const std::string& policy, double rate_per_min, double hours,
                                               std::uint64_t seed) {
  const auto& names = core::policy_names();
  if (std::find(names.begin(), names.end(), policy) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    return "--policy: unknown policy '" + policy + "' (known: " + known + ")";
  }
  if (!(rate_per_min > 0.0) || !std::isfinite(rate_per_min))
    return "--rate: must be a positive number of requests per minute";
  if (!(hours > 0.0) || hours > 24.0 * 366) return "--hours: must be in (0, 8784]";
  if (auto e = validate(w)) return e->message();
  core::PlantConfig with_policy = plant;
  with_policy.planner.policy = policy;
  auto checked = plant_for(with_policy, w);
  if (auto* e = std::get_if<std::string>(&checked)) return *e;
  SimSetup s;
  s.plant = std::get<core::PlantConfig>(std::move(checked));
  s.workload = w;
  s.policy = policy;
  s.rate_per_min = rate_per_min;
  s.hours = hours;
  s.seed = seed;
  return s;
}

Simulation::Simulation(SimSetup setup)
    : setup_(std::move(setup)),
      plant_(setup_.plant),
      devices_(make_devices(setup_.plant)),
      popularity_(setup_.workload, setup_.plant.discs, setup_.seed),
      rng_(setup_.seed * 4 + 4),
      clientele_(setup_.workload, setup_.plant.users.default_priority),
      disc_users_(ix(setup_.plant.discs), 0),
      motion_(ix(setup_.plant.columns)),
      gripper_busy_(ix(setup_.plant.columns), 0),
      offered_work_s_(ix(setup_.plant.columns), 0.0) {
  for (int p = setup_.plant.posts - 1; p >= 0; --p) free_posts_.push_back(p);
  manager_ = std::make_unique<core::Manager>(setup_.plant, static_cast<core::ManagerOutputs&>(*this), engine_.now());
}

Simulation::~Simulation() = default;

Device& Simulation::device(AgentId id) {
  const auto& cfg = setup_.plant;
  int i = 0;
  switch (id.kind) {
    case core::AgentKind::LinearElement:
      i = id.index;
      break;
    case core::AgentKind::Carousel:
      i = cfg.columns;
      break;
    case core::AgentKind::Player:
      i = cfg.columns + 1 + id.index;
      break;
    case core::AgentKind::SwitchingMatrix:
      i = cfg.columns + 1 + cfg.players();
      break;
  }
  Device& d = *devices_.at(ix(i));
  if (d.id() != id) throw std::out_of_range("no device " + core::to_string(id) + " in this plant");
  return d;
}

void Simulation::schedule(TimeUs at, EventPriority p, std::function<void()> fn) {
  engine_.at(at, p, [this, fn = std::move(fn)] {
    fn();
    sync_wakeup();
  });
}

// The manager is ticked at its next_wakeup(); one pending wakeup event,
// moved whenever the manager's answer changes.
void Simulation::sync_wakeup() {
  const TimeUs due = manager_->next_wakeup();
  if (due == wakeup_at_) return;
  engine_.cancel(wakeup_event_);
  wakeup_event_ = 0;
  wakeup_at_ = due;
  if (due == core::kNever) return;
  TimeUs at = std::max(due, engine_.now());
  if (at <= last_tick_) at = last_tick_ + kRetickUs;
  wakeup_event_ = engine_.at(at, EventPriority::Wakeup, [this] {
    wakeup_event_ = 0;
    wakeup_at_ = core::kNever;
    last_tick_ = engine_.now();
    manager_->tick(engine_.now());
    sync_wakeup();
  });
}

// --------------------------------------------------------------- the seam
void Simulation::send(const core::Action& a) {
  ++counts_.actions;
  Device* d = nullptr;
  try {
    d = &device(a.agent);
  } catch (const std::out_of_range& e) {
    ++counts_.device_refusals;
    schedule(engine_.now(), EventPriority::DeviceEnd,
             [this, a, why = std::string(e.what())] { report(a, false, why); });
    return;
  }
  const Begun b = d->begin(a, plant_);
  if (!b.ok) {
    ++counts_.device_refusals;
    if (counts_.refusal_examples.size() < kRefusalExamples)
      counts_.refusal_examples.push_back(core::to_string(a.agent) + " at " +
                                         std::to_string(core::to_seconds(engine_.now())) + " s: " + b.reason);
    schedule(engine_.now(), EventPriority::DeviceEnd, [this, a, why = b.reason] { report(a, false, why); });
    return;
  }
  if (b.hangs) return;
  if (a.agent.kind == core::AgentKind::LinearElement) gripper_busy_[ix(a.agent.index)] += b.duration;
  if (a.agent.kind == core::AgentKind::LinearElement)
    motion_[ix(a.agent.index)] = {
        a.kind == core::ActionKind::Move ? a.level : plant_.truth.gripper_level(a.agent.index),
        engine_.now() + b.duration};
  schedule(engine_.now() + b.duration, EventPriority::DeviceEnd, [this, a] { action_ended(a); });
}

void Simulation::action_ended(const core::Action& a) {
  const auto why = device(a.agent).end(a, plant_);
  if (!why && a.kind == core::ActionKind::Pick && a.place.kind == core::PlaceKind::CarouselSlot)
    ++counts_.carousel_transfers;
  report(a, !why, why.value_or(""));
}

void Simulation::report(const core::Action& a, bool ok, std::string reason) {
  manager_->on_report(core::ActionReport{a.id, a.agent, ok, std::move(reason)}, engine_.now());
}

// The manager's notes on faults and service changes: a healthy run has none.
void Simulation::note(core::TimeUs now, const std::string& text) {
  if (text.rfind("fault", 0) != 0 && text.find("out of service") == std::string::npos) return;
  ++counts_.faults;
  if (counts_.fault_examples.size() < kRefusalExamples)
    counts_.fault_examples.push_back(std::to_string(core::to_seconds(now)) + " s: " + text);
}

void Simulation::publish(const core::RequestStatus& s) {
  auto it = listeners_.find(s.id);
  if (it == listeners_.end()) return;  // still inside play(): nothing to do yet
  Listener& l = *it->second;
  if (s.state == RequestState::Playing && l.playing_at < 0) started_playing(l);
  if (core::is_final(s.state)) ended(l, s.state);
}

// -------------------------------------------------------------- listeners
DiscId Simulation::choose_disc(const Arrival& a) {
  DiscId d = a.disc;
  if (!setup_.workload.resample_busy_discs) return d;
  for (int i = 0; i < kResampleTries && disc_users_[ix(d)] > 0; ++i) d = popularity_.draw(rng_, engine_.now());
  return d;
}

// The least time the gripper of `column` needs to be at `level`, from now: a
// device action, once begun, runs to its end (the simulated devices have no
// way to stop one), then it travels from rest where that action leaves it.
double Simulation::reach_s(int column, int level) const {
  const Motion& m = motion_[ix(column)];
  const TimeUs now = engine_.now();
  if (now >= m.until) return core::to_seconds(plant_.timing.move(plant_.truth.gripper_level(column), level));
  return core::to_seconds(m.until - now) + core::to_seconds(plant_.timing.move(m.to, level));
}

BoundRequest Simulation::bound_inputs(DiscId disc) const {
  const auto& t = plant_.truth;
  const auto& tm = plant_.timing;
  const auto& cfg = plant_.config;
  const auto s = [](TimeUs us) { return core::to_seconds(us); };
  const auto least_to_player = [&](int from) {
    TimeUs best = std::numeric_limits<TimeUs>::max();
    for (int level : cfg.column.player_levels) best = std::min(best, tm.move(from, level));
    return s(best);
  };
  const int port = cfg.column.carousel_level;
  const double handle = s(tm.pick()) + s(tm.place());
  const double from_carousel = handle + least_to_player(port);
  BoundRequest b;
  b.load_s = s(tm.load());
  const core::Place w = t.where(disc);
  switch (w.kind) {
    case core::PlaceKind::Shelf: {
      b.gripper_work_s =
          std::min(handle + least_to_player(w.index), handle + s(tm.move(w.index, port)) + from_carousel);
      b.reach_s = reach_s(w.column, w.index);
      b.column = w.column;
      b.column_work_s = handle + std::min(least_to_player(w.index), s(tm.move(w.index, port)));
      b.setup_s = std::min(least_to_player(w.index), s(tm.move(port, w.index)));
      break;
    }
    case core::PlaceKind::Gripper:
      b.gripper_work_s = s(tm.place());
      break;
    case core::PlaceKind::CarouselSlot:
      b.gripper_work_s = from_carousel;
      break;
    case core::PlaceKind::Player: {
      const auto mode = t.player_mode(w.index);
      if (mode == core::PlayerMode::Loaded || mode == core::PlayerMode::Playing) b.load_s = 0.0;
      break;
    }
    case core::PlaceKind::None:
      break;
  }
  b.occupancy_s = b.load_s + s(tm.eject());
  return b;
}

void Simulation::arrive(const Arrival& a) {
  if (free_posts_.empty()) {
    ++counts_.no_post;
    return;
  }
  const DiscId disc = choose_disc(a);
  const TimeUs now = engine_.now();
  const UserId user = user_for(a);
  BoundRequest bound = bound_inputs(disc);
  auto [result, post] = play_at_a_free_post(user, disc, now);
  if (const auto* r = std::get_if<core::Rejection>(&result)) {
    ++counts_.rejected;
    ++counts_.rejections[core::to_string(r->code)];
    return;
  }
  free_posts_.erase(std::find(free_posts_.begin(), free_posts_.end(), post));
  ++counts_.accepted;
  ++disc_users_[ix(disc)];
  ++waiting_;
  auto l = std::make_unique<Listener>();
  l->id = std::get<core::RequestId>(result);
  l->arrival = a;
  l->arrival.user = user;
  clientele_.came(user);
  l->disc = disc;
  l->post = post;
  bound.arrival = now;
  bound.occupancy_s += core::to_seconds(a.listening);
  l->bound = bound;
  const core::Place w = plant_.truth.where(disc);
  const int column = w.kind == core::PlaceKind::Player ? setup_.plant.column_of_player(w.index) : w.column;
  if (column >= 0) offered_work_s_[ix(column)] += 2.0 * bound.gripper_work_s;
  if (a.patience != core::kNever && a.patience < core::kNever - now) {
    const core::RequestId id = l->id;
    l->give_up_event = engine_.at(now + a.patience, EventPriority::User, [this, id] {
      give_up(id);
      sync_wakeup();
    });
  }
  listeners_.emplace(l->id, std::move(l));
}

// The user of a coming request looks at a disc's page at the post they will
// most likely take (the lowest free one). The hint's user is the arrival's
// own name: who of the clientele comes is settled only at the arrival.
void Simulation::browse(const Arrival& a, DiscId disc) {
  if (!setup_.use_hints) return;
  const int post = free_posts_.empty() ? 0 : free_posts_.back();
  (void)manager_->hint(core::Hint{a.user, post, disc, engine_.now()}, engine_.now());
}

// The person of an arrival (the workload's clientele); a regular's factor is
// set before their first request, as an operator would have.
UserId Simulation::user_for(const Arrival& a) {
  const Clientele::Person p = clientele_.who(a);
  if (p.set_priority) (void)manager_->set_priority(p.user, a.priority, engine_.now());
  return p.user;
}

// The user sits at the lowest free post whose headphones are disconnected
// (the last listener gone and the matrix done with it). The manager may still
// hold such a post for a delivery that is being called off: then the next
// one, a few times at most (each try counts against the user's limits).
std::pair<core::Result<core::RequestId>, int> Simulation::play_at_a_free_post(const UserId& user, DiscId disc,
                                                                              TimeUs now) {
  core::Result<core::RequestId> result =
      core::Rejection{core::RejectReason::PostBusy, "every free post is still connected"};
  int tries = 0;
  for (auto it = free_posts_.rbegin(); it != free_posts_.rend() && tries < kPostTries; ++it) {
    if (plant_.truth.post_player(*it) != -1) continue;
    ++tries;
    result = manager_->play(core::PlayRequest{user, *it, disc}, now);
    const auto* r = std::get_if<core::Rejection>(&result);
    if (!r || r->code != core::RejectReason::PostBusy) return {result, *it};
  }
  return {result, -1};
}

void Simulation::give_up(core::RequestId id) {
  auto it = listeners_.find(id);
  if (it == listeners_.end() || it->second->playing_at >= 0) return;
  it->second->give_up_event = 0;
  (void)manager_->abandon(id, engine_.now());
}

void Simulation::started_playing(Listener& l) {
  const TimeUs now = engine_.now();
  l.playing_at = now;
  --waiting_;
  ++counts_.served;
  waits_s_.push_back(core::to_seconds(now - l.arrival.at));
  served_bounds_.push_back(l.bound);
  engine_.cancel(l.give_up_event);
  l.give_up_event = 0;
  const core::RequestId id = l.id;
  schedule(now + l.arrival.listening, EventPriority::User, [this, id] {
    auto it = listeners_.find(id);
    if (it != listeners_.end()) (void)manager_->stop(it->second->arrival.user, engine_.now());
  });
}

void Simulation::ended(Listener& l, RequestState s) {
  if (l.playing_at < 0) --waiting_;
  if (s == RequestState::Abandoned) {
    ++counts_.abandoned;
    counts_.abandoned_wait_s += core::to_seconds(engine_.now() - l.arrival.at);
  }
  if (s == RequestState::Failed) ++counts_.failed;
  engine_.cancel(l.give_up_event);
  free_posts_.push_back(l.post);
  std::sort(free_posts_.rbegin(), free_posts_.rend());
  --disc_users_[ix(l.disc)];
  clientele_.left(l.arrival.user);
  listeners_.erase(l.id);
}

// -------------------------------------------------------------------- run
SimResult Simulation::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  const TimeUs horizon = core::from_seconds(setup_.hours * 3600.0);
  const auto arrivals = generate_arrivals(setup_.workload, popularity_, setup_.rate_per_min, horizon, setup_.seed);
  counts_.requests = arrivals.size();
  // Arrivals chain: each schedules the next, so the event set stays small.
  std::function<void(std::size_t)> next = [&](std::size_t i) {
    if (i >= arrivals.size()) return;
    schedule(arrivals[i].at, EventPriority::User, [&, i] {
      arrive(arrivals[i]);
      next(i + 1);
    });
  };
  next(0);
  std::vector<HintArrival> hints;
  if (setup_.workload.hints) hints = generate_hints(*setup_.workload.hints, arrivals, popularity_, setup_.seed);
  std::function<void(std::size_t)> next_hint = [&](std::size_t i) {
    if (i >= hints.size()) return;
    schedule(hints[i].at, EventPriority::User, [&, i] {
      browse(arrivals[hints[i].arrival], hints[i].disc);
      next_hint(i + 1);
    });
  };
  next_hint(0);
  engine_.run_until(horizon, pacing_);
  const TimeUs cap = horizon + core::from_seconds(setup_.drain_hours * 3600.0);
  while (waiting_ > 0 && engine_.now() < cap)
    engine_.run_until(std::min(cap, engine_.now() + core::kUsPerSecond * 60), pacing_);
  counts_.unfinished = waiting_;
  measured_end_ = engine_.now();
  measured_busy_ = gripper_busy_;
  come_to_rest(cap);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;
  return collect(wall.count());
}

// Lets the last listeners finish and the plant settle, then counts the discs
// that are not back on a shelf: a healthy manager returns every one.
void Simulation::come_to_rest(TimeUs after) {
  const TimeUs cap = after + core::from_seconds(kRestCapHours * 3600.0);
  while (!listeners_.empty() && engine_.now() < cap)
    engine_.run_until(std::min(cap, engine_.now() + 60 * core::kUsPerSecond), pacing_);
  engine_.run_until(engine_.now() + core::from_seconds(kSettleS), pacing_);
  for (DiscId d = 0; d < plant_.truth.discs(); ++d)
    counts_.discs_out_of_place += plant_.truth.where(d).kind != core::PlaceKind::Shelf;
}

namespace {

WaitStats wait_stats(std::vector<double> w) {
  WaitStats s;
  if (w.empty()) return s;
  std::sort(w.begin(), w.end());
  double sum = 0;
  for (double x : w) sum += x;
  // Nearest rank: the smallest wait that at least q of the listeners got.
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(w.size())));
    return w[std::min(w.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.mean_s = sum / static_cast<double>(w.size());
  s.p50_s = rank(0.50);
  s.p95_s = rank(0.95);
  s.p99_s = rank(0.99);
  s.max_s = w.back();
  return s;
}

}  // namespace

SimResult Simulation::collect(double wall_s) const {
  SimResult r = counts_;
  r.policy = setup_.policy;
  r.workload = setup_.workload.name;
  r.rate_per_min = setup_.rate_per_min;
  r.seed = setup_.seed;
  r.wait = wait_stats(waits_s_);
  const double span_s = std::max(1e-9, core::to_seconds(measured_end_));
  const double horizon_s = setup_.hours * 3600.0;
  for (std::size_t c = 0; c < gripper_busy_.size(); ++c) {
    r.gripper_utilization.push_back(std::min(1.0, core::to_seconds(measured_busy_[c]) / span_s));
    r.offered_load.push_back(offered_work_s_[c] / horizon_s);
  }
  r.events = engine_.events_processed();
  r.sim_hours = setup_.hours;
  r.wall_s = wall_s;
  r.bound = wait_lower_bound(served_bounds_, setup_.plant.columns, setup_.plant.players());
  r.hinted_workload = setup_.workload.hints.has_value();
  r.hints_used = r.hinted_workload && setup_.use_hints;
  r.hints = manager_->hint_counts();
  return r;
}

}  // namespace mhm::sim
