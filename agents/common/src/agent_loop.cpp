#include "mhm/agents/agent_loop.hpp"

#include <algorithm>

namespace mhm::agents {

using core::ActionKind;
using core::AgentKind;
using core::PlaceKind;

namespace {

// Causes are recent (the manager sends a command once it has their reports):
// this many peers' reports are remembered. As many of our own commands are:
// a replay is a copy of a recent one (an older one is refused by the device
// whose state has moved on, or runs a second time: the bound is the cost of
// a memory that never grows).
constexpr std::size_t kHeardKept = 4096;

// Where a linear element's pick or place hands a disc to or from a peer (a
// player's tray, a carousel slot): that peer, and the place's index among the
// peer's place_actions (mhm.idl AgentStatus).
struct HandoffPlace {
  core::AgentId peer;
  std::size_t index;
};
std::optional<HandoffPlace> handoff_place(const core::Action& a) {
  if (a.agent.kind != AgentKind::LinearElement || (a.kind != ActionKind::Pick && a.kind != ActionKind::Place))
    return std::nullopt;
  if (a.place.kind == PlaceKind::Player) return HandoffPlace{core::player(a.place.index), 0};
  if (a.place.kind == PlaceKind::CarouselSlot && a.place.index >= 0)
    return HandoffPlace{core::carousel(), static_cast<std::size_t>(a.place.index)};
  return std::nullopt;
}

// Peer actions that hold an interlock while they run: a hand-off at a slot.
bool engages_carousel(const core::Action& a) {
  const auto place = handoff_place(a);
  return place && place->peer == core::carousel();
}

// The hand-off places an agent owns: a player its tray, the carousel its slots.
std::size_t own_places(core::AgentId id, const core::PlantConfig& cfg) {
  if (id.kind == AgentKind::Player) return 1;
  if (id.kind == AgentKind::Carousel) return std::min<std::size_t>(cfg.carousel.slots, wire::kMaxStatusHandoffs);
  return 0;
}

std::string ids_text(const std::vector<core::ActionId>& ids) {
  std::string out;
  for (core::ActionId id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

}  // namespace

bool RecentIds::insert(core::ActionId id) {
  if (!ids_.insert(id).second) return false;
  order_.push_back(id);
  while (order_.size() > kept_) {
    ids_.erase(order_.front());
    order_.pop_front();
  }
  return true;
}

AgentLoop::AgentLoop(core::AgentId id, const core::PlantConfig& cfg, LoopOptions options,
                     std::unique_ptr<Device> device)
    : id_(id),
      options_(options),
      plant_(cfg),
      device_(std::make_unique<FaultyDevice>(std::move(device))),
      unreported_(kHeardKept),
      received_(kHeardKept) {
  device_->inject(options_.inject);
  activity_.place_actions.assign(own_places(id_, cfg), 0);
}

void AgentLoop::resume(const wire::AgentActivity& record) {
  activity_.last_report = record.last_report;
  activity_.handoffs = record.handoffs;
  // A record older than the hand-offs knows no place's latest action.
  if (record.place_actions.size() == activity_.place_actions.size()) activity_.place_actions = record.place_actions;
  // What the record says ended here was received before the restart.
  if (const core::ActionId last = record.last_report.action().action_id(); last != 0) received_.insert(last);
  for (const wire::Report& h : record.handoffs) received_.insert(h.action().action_id());
}

// ---------------------------------------------------------------- events

void AgentLoop::command(const core::Action& a, Clock::time_point now) {
  if (replayed(a.id)) return;
  pending_.push_back(Pending{a, now});
  if (!current_) start_next(now);
}

// A command received before is not run again, and nothing is sent for it:
// the earlier end stands. Its report was written once, reliably, and the
// latest end is in our status too (last_report), where a restarted manager
// looks for the end of what it sent before its crash; the manager never
// sends a command twice (a missing report is a fault it replans, with new
// action ids), so a second report would answer no one. And answering every
// copy would let whoever records the bus make this agent write reports at
// will, each the end of an action the manager no longer waits for.
bool AgentLoop::replayed(core::ActionId id) {
  if (received_.insert(id)) return false;
  const bool waiting =
      std::any_of(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.action.id == id; });
  log("command " + std::to_string(id) + " replayed: ignored (" +
      (current_action() == id ? "running"
       : waiting              ? "waiting for the device"
                              : "already ended: its report stands") +
      ")");
  return true;
}

void AgentLoop::malformed(const wire::Command& c, const std::string& reason) {
  if (replayed(c.action_id())) return;
  log("malformed command " + std::to_string(c.action_id()) + ": " + reason);
  ++activity_.actions_failed;
  wire::Report r;
  r.action(c);
  r.ok(false);
  r.reason(reason.substr(0, 256));
  activity_.last_report = r;
  out_.reports.push_back(std::move(r));
  out_.status_changed = true;
}

void AgentLoop::peer_command(const core::Action& a, Clock::time_point now) {
  // Commands and reports come from different writers: a report heard before
  // its command ended the interlock the command would start.
  if (a.agent == id_ || heard_.contains(a.id)) return;
  unreported_.insert(a.id);
  interlock(a, true);
  if (!current_) start_next(now);
}

void AgentLoop::peer_report(const core::Action& a, bool ok, const std::string& reason, Clock::time_point now) {
  if (a.agent == id_) return;
  interlock(a, false);
  // Heard twice (from its report and from the peer's status): applied once.
  const bool first = !heard_.contains(a.id);
  heard(a.id, ok, reason);
  unreported_.erase(a.id);
  if (ok && first) {
    // We hear only our peers (mhm/wire/partitions.hpp): the report is the
    // truth even where our picture of the rest of the plant is stale.
    const auto place = handoff_place(a);
    const bool ours = place && place->peer == id_;
    if (!undone_by_late_report(a)) plant_.truth.mirror(a);
    if (ours) mark_place(place->index, a.id);
    out_.status_changed = true;  // only published if our own part changed (a disc on our tray, in our slot)
  }
  if (!current_) start_next(now);
}

void AgentLoop::peer_status(const wire::AgentStatus& s, Clock::time_point now) {
  wire::AgentRef ref;
  ref.kind(s.kind());
  ref.index(s.index());
  const auto checked = wire::from_wire(ref, plant_.config);
  const core::AgentId* peer = wire::value(checked);
  if (peer == nullptr || *peer == id_) return;
  learn_missed_report(*peer, s, now);
  learn_missed_handoffs(*peer, s, now);
  const auto [last, first_heard] = peer_heard_.try_emplace(*peer, now);
  const auto silent = now - last->second;
  last->second = now;
  if (!first_heard && silent > options_.resync_after) {
    synced_peers_.erase(*peer);
    // The report that would have ended its interlock may be lost too: an
    // idle peer holds none.
    if (s.current_action() == 0) {
      if (peer->kind == AgentKind::Carousel) plant_.carousel_rotating = false;
      if (peer->kind == AgentKind::LinearElement)
        plant_.engaged_with_carousel[static_cast<std::size_t>(peer->index)] = false;
    }
    log("heard " + core::to_string(*peer) + " again after " +
        std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(silent).count()) +
        " ms: its part is learnt again from its status");
  }
  if (synced_peers_.count(*peer)) return;
  synced_peers_.insert(*peer);
  // A late starter learns its peers' parts; our own part stays our own truth.
  const wire::AgentStatus mine = wire::status_of(id_, plant_.truth, activity_);
  if (auto err = wire::adopt_status(s, plant_.config, plant_.truth))
    log("status of " + core::to_string(*peer) + " refused: " + *err);
  else
    replay_handoffs_to(*peer, s);
  wire::adopt_status(mine, plant_.config, plant_.truth);
  out_.status_changed = true;
  if (!current_) start_next(now);
}

void AgentLoop::arm(Fault f) {
  device_->inject(f);
  log(std::string("fault armed: ") + to_string(f));
  out_.status_changed = true;
}

void AgentLoop::tick(Clock::time_point now) {
  if (current_ && now >= current_->ends) finish_current();
  if (!current_) start_next(now);
}

void AgentLoop::forget_peers() {
  synced_peers_.clear();
  peer_heard_.clear();
  std::fill(plant_.engaged_with_carousel.begin(), plant_.engaged_with_carousel.end(), false);
  plant_.carousel_rotating = false;
}

// ---------------------------------------------------------------- outputs

std::optional<Clock::time_point> AgentLoop::next_wake() const {
  if (current_) return current_->ends;
  if (!pending_.empty()) return pending_.front().received + options_.cause_wait;
  return std::nullopt;
}

Outbox AgentLoop::take() {
  Outbox out;
  std::swap(out, out_);
  return out;
}

wire::AgentActivity AgentLoop::activity() const {
  wire::AgentActivity act = activity_;
  act.state = device_->fault() == Fault::Jam ? wire::AgentState::Jammed
              : current_                     ? wire::AgentState::Busy
                                             : wire::AgentState::Idle;
  act.current_action = current_action();
  return act;
}

// ---------------------------------------------------------------- the device

void AgentLoop::start_next(Clock::time_point now) {
  while (!current_ && !pending_.empty()) {
    const Pending p = pending_.front();
    const core::Action& a = p.action;
    if (auto why = failed_cause(a)) {
      pending_.pop_front();
      refuse(a, *why);
      continue;
    }
    const Begun b = device_->begin(a, plant_);
    if (!b.ok) {
      const std::vector<core::ActionId> unheard = unheard_causes(a);
      // Held: a report still on its way may make it possible. A jammed
      // device refuses whatever comes.
      const bool jammed = device_->fault() == Fault::Jam;
      if (!unheard.empty() && !jammed && now < p.received + options_.cause_wait) return;
      pending_.pop_front();
      const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(now - p.received).count();
      refuse(a, unheard.empty() || jammed ? b.reason
                                          : b.reason + " (waited " + std::to_string(waited) +
                                                " ms for the report of cause " + ids_text(unheard) + ", not heard)");
      continue;
    }
    pending_.pop_front();
    if (b.hangs) {
      log(std::string(core::to_string(a.kind)) + " " + std::to_string(a.id) + " hangs (injected): no report");
      continue;
    }
    current_ = InFlight{a, now + scaled(b.duration)};
    out_.status_changed = true;
  }
}

void AgentLoop::finish_current() {
  const core::Action a = current_->action;
  current_.reset();
  const auto failure = device_->end(a, plant_);
  if (failure)
    ++activity_.actions_failed;
  else
    ++activity_.actions_done;
  if (failure || options_.verbose)
    log(std::string(core::to_string(a.kind)) + " " + std::to_string(a.id) +
        (failure ? " failed: " + *failure : " done"));
  report(a, !failure, failure.value_or(""));
}

void AgentLoop::refuse(const core::Action& a, const std::string& reason) {
  log("refused " + std::string(core::to_string(a.kind)) + " " + std::to_string(a.id) + ": " + reason);
  ++activity_.actions_failed;
  report(a, false, reason);
}

void AgentLoop::report(const core::Action& a, bool ok, const std::string& reason) {
  out_.reports.push_back(wire::to_wire(a, core::ActionReport{a.id, a.agent, ok, reason}));
  activity_.last_report = out_.reports.back();
  out_.status_changed = true;
  if (!ok) return;
  if (id_.kind == AgentKind::Player) mark_place(0, a.id);  // all a player does is at its tray
  if (handoff_place(a)) handed_off(out_.reports.back());
}

// Ours, one per peer's place: the newest replaces the one before it there.
void AgentLoop::handed_off(const wire::Report& r) {
  auto& list = activity_.handoffs;
  std::erase_if(list, [&](const wire::Report& h) { return h.action().place() == r.action().place(); });
  list.push_back(r);
  if (list.size() > wire::kMaxStatusHandoffs) list.erase(list.begin());
}

void AgentLoop::mark_place(std::size_t index, core::ActionId id) {
  if (index < activity_.place_actions.size())
    activity_.place_actions[index] = std::max(activity_.place_actions[index], id);
}

void AgentLoop::interlock(const core::Action& peer_action, bool on) {
  if (engages_carousel(peer_action))
    plant_.engaged_with_carousel[static_cast<std::size_t>(peer_action.agent.index)] = on;
  if (peer_action.kind == ActionKind::Rotate) plant_.carousel_rotating = on;
}

// ---------------------------------------------------------------- causes

void AgentLoop::heard(core::ActionId id, bool ok, const std::string& reason) {
  if (heard_.insert_or_assign(id, Heard{ok, reason}).second) heard_order_.push_back(id);
  while (heard_order_.size() > kHeardKept) {
    heard_.erase(heard_order_.front());
    heard_order_.pop_front();
  }
}

// A peer's report written while our link was cut past the participant lease
// never reaches us, but its latest status does, and carries its latest end
// of action: a hand-off onto our tray or into our slot is learnt from it. Only
// an action this process heard commanded: a process started since never
// replays a peer's old end onto a record that has moved on.
void AgentLoop::learn_missed_report(const core::AgentId& peer, const wire::AgentStatus& s, Clock::time_point now) {
  const wire::Report& last = s.last_report();
  const core::ActionId id = last.action().action_id();
  if (id == 0 || !unreported_.contains(id) || heard_.contains(id)) return;
  const auto a = action_of(last, peer);
  if (!a) return;
  if (options_.verbose)
    log("learnt the end of " + core::to_string(peer) + "'s action " + std::to_string(id) +
        " from its status (its report not heard)");
  peer_report(*a, last.ok(), last.reason().to_string(), now);
}

// The action a report in `by`'s status echoes; none when it does not fit the
// plant or is another agent's.
std::optional<core::Action> AgentLoop::action_of(const wire::Report& r, const core::AgentId& by) const {
  const auto converted = wire::from_wire(r.action(), plant_.config);
  const core::Action* a = wire::value(converted);
  if (a == nullptr || a->agent != by) return std::nullopt;
  return *a;
}

// A linear element's hand-off at one of our places whose report we never
// heard (we were cut off past the participant lease; nor did we see it
// begin), newer than what we know happened there: it is in the linear
// element's status, and it is applied as its report.
void AgentLoop::learn_missed_handoffs(const core::AgentId& peer, const wire::AgentStatus& s, Clock::time_point now) {
  for (const wire::Report& r : s.handoffs()) {
    const core::ActionId id = r.action().action_id();
    if (!r.ok() || heard_.contains(id)) continue;
    const auto a = action_of(r, peer);
    if (!a) continue;
    const auto place = handoff_place(*a);
    if (!place || place->peer != id_ || place->index >= activity_.place_actions.size() ||
        id <= activity_.place_actions[place->index])
      continue;
    log("learnt " + core::to_string(peer) + "'s " + core::to_string(a->kind) + " " + std::to_string(id) + " at " +
        core::to_string(a->place) + " from its status (its report not heard)");
    peer_report(*a, true, "", now);
    learnt_at_[place->index] = id;
  }
}

// A report that comes late (a 3 s cut: reliable, it arrives after the
// status) of an action older than the hand-off learnt from that status at
// one of our places must not undo it: the pick of the old disc from our tray,
// or the pick from a shelf of the very disc the learnt place put on our tray,
// would take the disc there off it. Only after a hand-off learnt: otherwise
// reports arrive in their order.
bool AgentLoop::undone_by_late_report(const core::Action& a) const {
  if (learnt_at_.empty()) return false;
  std::optional<std::size_t> index;
  if (const auto place = handoff_place(a); place && place->peer == id_) index = place->index;
  if (!index && a.disc >= 0 && a.disc < plant_.truth.discs()) {
    const core::Place w = plant_.truth.where(a.disc);
    if (id_.kind == AgentKind::Player && w.kind == PlaceKind::Player && w.index == id_.index) index = 0;
    if (id_.kind == AgentKind::Carousel && w.kind == PlaceKind::CarouselSlot && w.index >= 0)
      index = static_cast<std::size_t>(w.index);
  }
  if (!index) return false;
  const auto learnt = learnt_at_.find(*index);
  return learnt != learnt_at_.end() && a.id < learnt->second;
}

// Adopting a peer's part from its status: a hand-off of ours at its place
// that is newer than what its status knows happened there was missed by it,
// and stays in our picture. Oldest first, so the latest at a place wins.
void AgentLoop::replay_handoffs_to(const core::AgentId& peer, const wire::AgentStatus& s) {
  std::vector<core::Action> newer;
  for (const wire::Report& r : activity_.handoffs) {
    const auto a = action_of(r, id_);
    if (!a) continue;
    const auto place = handoff_place(*a);
    if (!place || place->peer != peer) continue;
    const core::ActionId known = place->index < s.place_actions().size() ? s.place_actions()[place->index] : 0;
    if (a->id > known) newer.push_back(*a);
  }
  std::sort(newer.begin(), newer.end(), [](const core::Action& x, const core::Action& y) { return x.id < y.id; });
  for (const core::Action& a : newer) plant_.truth.mirror(a);
}

std::optional<std::string> AgentLoop::failed_cause(const core::Action& a) const {
  for (core::ActionId c : a.causes)
    if (auto it = heard_.find(c); it != heard_.end() && !it->second.ok)
      return "cause " + std::to_string(c) + " failed: " + it->second.reason;
  return std::nullopt;
}

std::vector<core::ActionId> AgentLoop::unheard_causes(const core::Action& a) const {
  std::vector<core::ActionId> out;
  for (core::ActionId c : a.causes)
    if (!heard_.contains(c)) out.push_back(c);
  return out;
}

Clock::duration AgentLoop::scaled(core::TimeUs duration) const {
  const double us = static_cast<double>(duration) / options_.time_scale;
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(us));
}

}  // namespace mhm::agents
