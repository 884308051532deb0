// The Motion and Housekeeping Manager: requests in, commands out.
//
// Flow (paper, Fig. 1): a request becomes a macro action in the list of the
// linear element of its disc's column (high-level planner). Whenever a
// gripper has nothing left to start, the least macro action of its list is
// expanded into elementary actions in the procedural net (low-level planner),
// choosing player, shelf, carousel slot and angle from the predicted state.
// The executor sends every action whose parents are done and matches the
// end-of-action reports, which update the current state.

#include "mhm/core/manager.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/executor.hpp"
#include "mhm/core/fault_policy.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/housekeeper.hpp"
#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/reconciler.hpp"
#include "mhm/core/route.hpp"
#include "mhm/core/route_estimator.hpp"
#include "mhm/core/statistics.hpp"
#include "mhm/core/timing.hpp"
#include "mhm/core/users.hpp"

namespace mhm::core {

namespace {

std::size_t ix(int i) { return static_cast<std::size_t>(i); }

struct RequestRecord {
  RequestStatus status;
  MacroId macro{0};     // while its macro action waits in a list
  TaskId task{0};       // while its actions are in the net
  bool withdrawn{false};  // cancelled or abandoned after commit: stop on arrival
  int attempts{0};
};

constexpr std::size_t kFinalKept = 2048;  // ended requests still answered by request()

}  // namespace

struct Manager::Impl {
  Impl(const PlantConfig& c, ManagerOutputs& o, TimeUs now, PlantState initial)
      : cfg(c),
        out(o),
        timing(c),
        housekeeper(c, timing),
        stats(c.discs, c.housekeeper.half_life_h * 3600.0),
        users(c.users),
        planner(c.columns, make_policy(c.planner.policy)),
        current(std::move(initial)),
        faults(c.discs),
        plan(current),
        low_level(cfg, timing, plan, out),
        executor(cfg, timing, plan, service, out),
        routes(cfg, timing, plan, service, faults, housekeeper, [this](TimeUs t) -> const std::vector<double>& {
          return popularity(t);
        }),
        reconciler(current, plan, faults, out),
        by_disc(ix(c.discs), 0),
        by_post(ix(c.posts), 0),
        idle_since(ix(c.columns), kNever),
        settled(ix(c.columns), false),
        start(now) {}

  const PlantConfig cfg;
  ManagerOutputs& out;
  TimingModel timing;
  Housekeeper housekeeper;
  RequestStatistics stats;
  UserRegistry users;
  HighLevelPlanner planner;
  PlantState current;
  FaultPolicy faults;
  AgentService service;
  Plan plan;
  LowLevelPlanner low_level;
  Executor executor;
  RouteEstimator routes;
  Reconciler reconciler;

  std::map<RequestId, RequestRecord> requests;
  std::deque<RequestStatus> finals;
  std::unordered_map<UserId, RequestId> by_user;
  std::vector<RequestId> by_disc;
  std::vector<RequestId> by_post;
  std::vector<TimeUs> idle_since;
  std::vector<bool> settled;

  RequestId next_request{1};
  MacroId next_macro{1};
  std::uint64_t served{0};
  std::uint64_t ended{0};
  double wait_sum_s{0};
  TimeUs start;
  TimeUs popularity_at{-1};
  std::vector<double> popularity_cache;

  // ---------------------------------------------------------------- helpers
  bool in_service(AgentId a) const { return service.in_service(a); }

  const std::vector<double>& popularity(TimeUs now) {
    if (now != popularity_at) {
      popularity_cache = stats.weights(now);
      popularity_at = now;
    }
    return popularity_cache;
  }

  void note(TimeUs now, const std::string& text) { out.note(now, text); }

  void user_touched(const UserId& u) {
    if (auto r = users.record(u)) return out.user_changed(*r);
    UserRecord gone;  // forgotten by the registry: nothing of it to keep
    gone.user = u;
    out.user_changed(gone);
  }

  void publish(RequestRecord& r, RequestState s, std::string reason, TimeUs now) {
    r.status.state = s;
    r.status.reason = std::move(reason);
    r.status.changed_at = now;
    out.publish(r.status);
  }

  // ------------------------------------------------------------- planning
  // A gripper takes its next macro action once nothing of its own is left to
  // start: the decision is made as late as possible, with the most requests
  // known, from the predicted state where its current work leaves it.
  bool can_commit(int c) const {
    return in_service(linear_element(c)) && plan.net().waiting_on(linear_element(c)) == 0;
  }

  void plan_all(TimeUs now) {
    bool progress = true;
    while (progress) {
      progress = false;
      for (int c = 0; c < cfg.columns; ++c) {
        if (!can_commit(c) || planner.pending(c).empty()) continue;
        auto estimate = [&](const MacroAction& m) -> std::optional<double> {
          auto r = routes.route(m, now);
          if (!r) return std::nullopt;
          return r->estimate_s;
        };
        const auto chosen = planner.select(c, estimate, now);
        if (!chosen) continue;
        const MacroAction m = *planner.take(*chosen);
        // The same route as select's: nothing changed since.
        if (const auto r = routes.route(m, now)) commit(m, *r, now);
        progress = true;
      }
    }
  }

  void commit(const MacroAction& m, const Route& r, TimeUs now) {
    const TaskId t = plan.open(Task{});
    Task& task = *plan.task(t);
    task.disc = m.disc;
    task.request = m.request;
    if (m.kind == MacroKind::Deliver) {
      task.kind = TaskKind::Deliver;
      task.player = r.player;
      RequestRecord& rec = requests.at(m.request);
      task.post = rec.status.post;
      rec.macro = 0;
      rec.task = t;
      rec.status.player = r.player;
      std::string how = "player " + std::to_string(r.player);
      if (r.to_column != r.column)
        how += " through the carousel (column " + std::to_string(r.column) + " -> " +
               std::to_string(r.to_column) + ")";
      publish(rec, RequestState::Assigned, how, now);
    } else {
      task.kind = m.kind == MacroKind::Return ? TaskKind::Return : TaskKind::Stow;
    }
    low_level.expand(t, r, m.disc, now);
  }

  // ------------------------------------------------------------- executor
  void dispatch(TimeUs now) {
    executor.dispatch(now, [&](const Task& task) {
      if (task.kind != TaskKind::Deliver) return;
      auto it = requests.find(task.request);
      if (it != requests.end() && it->second.status.state == RequestState::Assigned)
        publish(it->second, RequestState::Executing, it->second.status.reason, now);
    });
  }

  void on_report(const ActionReport& r, TimeUs now) {
    auto accepted = executor.accept(r);
    if (const auto* ignored = std::get_if<std::string>(&accepted)) return note(now, *ignored);
    const NetNode n = std::get<NetNode>(std::move(accepted));
    if (!r.ok) {
      fault(n, r.reason.empty() ? "failed" : r.reason, false, now);
    } else {
      faults.on_success(n.action);
      if (auto err = current.apply(n.action))
        note(now, "report of " + to_string(n.action.agent) + " contradicts the manager's state: " + *err);
      else if (n.action.disc != kNoDisc &&
               (n.action.kind == ActionKind::Pick || n.action.kind == ActionKind::Place))
        out.disc_moved(n.action.disc, current.where(n.action.disc));
      if (const auto playing = plan.complete(n.action.id)) reached_playing(*playing, now);
      unsettle_for(n.action.agent);
    }
    after_change(now);
  }

  // A delivery's disc plays to its post: the request is playing, or, withdrawn meanwhile, stopped at once.
  void reached_playing(const Task& task, TimeUs now) {
    auto rit = requests.find(task.request);
    if (rit == requests.end()) return;
    RequestRecord& rec = rit->second;
    rec.task = 0;
    if (rec.withdrawn) {
      stop_playing(task.disc, task.player, task.post, now);
      release_post(rec.status.post, rec.status.id);
      finish_record(rit);
      return;
    }
    now_playing(rec, "player " + std::to_string(task.player), now);
  }

  // The listener hears the disc: the request is served, its wait ends.
  void now_playing(RequestRecord& rec, std::string reason, TimeUs now) {
    rec.status.playing_at = now;
    ++served;
    wait_sum_s += to_seconds(now - rec.status.accepted_at);
    publish(rec, RequestState::Playing, std::move(reason), now);
  }

  // Disconnect, eject, and a Return macro action to bring the disc home.
  void stop_playing(DiscId d, int p, PostId post, TimeUs now) {
    const TaskId t = plan.open(Task{.kind = TaskKind::Stop});
    low_level.switching(t, ActionKind::Disconnect, post, p, {}, now);
    low_level.player_action(t, ActionKind::Eject, p, d, {}, now);
    add_return(d, p, now);
  }

  void add_return(DiscId d, int p, TimeUs now) {
    MacroAction m;
    m.id = next_macro++;
    m.kind = MacroKind::Return;
    m.column = cfg.column_of_player(p);
    m.disc = d;
    m.player = p;
    m.created = now;
    planner.add(m);
  }

  // ---------------------------------------------------------------- faults
  void fault(const NetNode& n, const std::string& reason, bool timed_out, TimeUs now) {
    const AgentId agent = n.action.agent;
    const std::string what = to_string(agent) + " " + to_string(n.action.kind) + ": " + reason;
    note(now, "fault: " + what);
    // The order matters: a timeout's disc is uncertain before its agent goes
    // out of service; a failure takes the agent out before its disc's doubt.
    if (timed_out) {
      // The outcome is unknown: the disc it handled is not promised to
      // anyone until an audit finds it, and the agent is out of service.
      (void)faults.disc_failed(n.action, true);
      fail_waiting_for_uncertain(now);
      take_out(agent, OutOfService::Faulted, *faults.agent_failed(n.action, true), now);
    } else {
      if (auto why = faults.agent_failed(n.action, false)) take_out(agent, OutOfService::Faulted, *why, now);
      if (auto why = faults.disc_failed(n.action, false)) {
        note(now, *why);
        fail_waiting_for_uncertain(now);
      }
    }
    const Task task = plan.task_copy(n.task);
    plan.drop(n.action.id);
    withdraw_task(n.task, task, what, now);
    recover_orphans(now);
  }

  // A request still waiting in a list for a disc nobody can now promise ends
  // with the reason instead of waiting for ever (an audit can find the disc).
  void fail_waiting_for_uncertain(TimeUs now) {
    std::vector<RequestId> doomed;
    for (const auto& [id, rec] : requests)
      if (rec.macro != 0 && faults.uncertain(rec.status.disc)) doomed.push_back(id);
    for (RequestId id : doomed) {
      auto it = requests.find(id);
      planner.remove(it->second.macro);
      it->second.macro = 0;
      end_request(it, RequestState::Failed,
                  "disc " + std::to_string(it->second.status.disc) + "'s whereabouts became uncertain", now);
    }
  }

  // Removes the task's actions not yet started (they would act on a plan
  // that no longer holds) and puts its request back in a list (once), or
  // fails it with the reason. `task` is the task as it was before the fault.
  void withdraw_task(TaskId t, const Task& task, const std::string& why, TimeUs now) {
    plan.withdraw(t);
    if (task.kind != TaskKind::Deliver || task.to_play <= 0) return;
    auto rit = requests.find(task.request);
    if (rit == requests.end()) return;
    RequestRecord& rec = rit->second;
    rec.task = 0;
    if (rec.withdrawn) {
      release_post(rec.status.post, rec.status.id);
      finish_record(rit);
      return;
    }
    if (++rec.attempts < FaultPolicy::kMaxAttempts && !faults.uncertain(rec.status.disc)) {
      queue_deliver(rec, now);
      publish(rec, RequestState::Queued, "replanned after a fault: " + why, now);
    } else {
      end_request(rit, RequestState::Failed, "a fault made it impossible: " + why, now);
    }
  }

  // Work that will bring the disc home or to its listener is already there.
  bool disc_has_work(DiscId d) const {
    if (RequestId r = by_disc[ix(d)]; r != 0) {
      // A Deliver cannot take a disc out of a player: that needs a stop first.
      if (plan.predicted().where(d).kind != PlaceKind::Player) return true;
      auto it = requests.find(r);
      if (it != requests.end() && (it->second.task != 0 || it->second.status.state == RequestState::Playing))
        return true;
    }
    for (const auto& [id, n] : plan.net().nodes())
      if (n.action.disc == d) return true;
    for (int c = 0; c < cfg.columns; ++c)
      for (const auto& m : planner.pending(c))
        if (m.disc == d && m.kind != MacroKind::Deliver) return true;
    return false;
  }

  // A disc left where nobody will take it (in a gripper, a slot, a player)
  // gets the work that brings it home; a post left connected to no listener
  // is disconnected.
  void recover_orphans(TimeUs now) {
    for (DiscId d = 0; d < plan.predicted().discs(); ++d) {
      const Place w = plan.predicted().where(d);
      if (w.kind == PlaceKind::Shelf || w.kind == PlaceKind::None || faults.uncertain(d)) continue;
      if (disc_has_work(d)) continue;
      note(now, "recovering disc " + std::to_string(d) + " from " + to_string(w));
      if (w.kind == PlaceKind::Player) {
        if (plan.player_has_work(w.index, cfg.column_of_player(w.index))) continue;
        const PlayerMode mode = plan.predicted().player_mode(w.index);
        if (mode == PlayerMode::Loaded || mode == PlayerMode::Playing) {
          const TaskId t = plan.open(Task{.kind = TaskKind::Stop});
          low_level.player_action(t, ActionKind::Eject, w.index, d, {}, now);
        }
        add_return(d, w.index, now);
        continue;
      }
      MacroAction m;
      m.id = next_macro++;
      m.disc = d;
      m.created = now;
      m.kind = MacroKind::Stow;
      m.column = w.kind == PlaceKind::Gripper ? w.column : routes.first_column_in_service();
      if (m.column < 0) continue;
      planner.add(m);
    }
    for (PostId q = 0; q < plan.predicted().posts(); ++q) {
      const int p = plan.predicted().post_player(q);
      if (p < 0) continue;
      RequestId r = by_post[ix(q)];
      auto it = requests.find(r);
      const bool listening = it != requests.end() && it->second.status.player == p &&
                             it->second.status.state == RequestState::Playing;
      if (listening || (it != requests.end() && it->second.task != 0)) continue;
      if (low_level.switching_pending(q)) continue;
      const TaskId t = plan.open(Task{.kind = TaskKind::Stop});
      low_level.switching(t, ActionKind::Disconnect, q, p, {}, now);
    }
  }

  void take_out(AgentId a, OutOfService reason, const std::string& why, TimeUs now) {
    if (!service.take_out(a, reason, why)) return;
    note(now, to_string(a) + " out of service: " + why);
    // Work not yet started on it goes back to the planner.
    std::set<TaskId> affected;
    for (const auto& [id, n] : plan.net().nodes()) {
      if (n.state != NodeState::Waiting) continue;
      if (n.action.agent == a || std::find(n.chains.begin(), n.chains.end(), a) != n.chains.end())
        affected.insert(n.task);
    }
    for (TaskId t : affected) withdraw_task(t, plan.task_copy(t), to_string(a) + " out of service: " + why, now);
    recover_orphans(now);
    explain_waits(now);
  }

  void bring_in(AgentId a, OutOfService reason, TimeUs now) {
    const std::optional<bool> back = service.bring_in(a, reason);
    if (!back) return;
    faults.trust(a);
    if (*back) {
      note(now, to_string(a) + " back in service");
      explain_waits(now);
    }
  }

  // Requests held by an agent out of service say so in their status.
  void explain_waits(TimeUs now) {
    for (auto& [id, rec] : requests) {
      if (rec.status.state != RequestState::Queued) continue;
      const Place w = plan.predicted().where(rec.status.disc);
      std::string why;
      if (w.kind == PlaceKind::Shelf && !in_service(linear_element(w.column)))
        why = "waiting: " + to_string(linear_element(w.column)) + " is out of service";
      else if (!in_service(switching_matrix()))
        why = "waiting: the switching matrix is out of service";
      const bool stale = why.empty() && rec.status.reason.rfind("waiting:", 0) == 0;
      if ((!why.empty() && why != rec.status.reason) || stale) publish(rec, RequestState::Queued, why, now);
    }
  }

  void check_timeouts(TimeUs now) {
    for (const NetNode& n : executor.overdue(now)) {
      if (plan.net().find(n.action.id) == nullptr) continue;
      executor.release(n.action.agent);
      fault(n, "timed out", true, now);
    }
  }

  // ---------------------------------------------------------- housekeeping
  void unsettle_for(AgentId a) {
    if (a.kind == AgentKind::LinearElement) settled[ix(a.index)] = false;
  }

  bool column_idle(int c) const {
    const AgentId le = linear_element(c);
    return in_service(le) && planner.pending(c).empty() && plan.net().waiting_on(le) == 0 &&
           !executor.busy(le) && plan.predicted().gripper(c) == kNoDisc;
  }

  void housekeep(TimeUs now) {
    if (!cfg.housekeeper.enabled) return;
    for (int c = 0; c < cfg.columns; ++c) {
      if (!column_idle(c)) {
        idle_since[ix(c)] = kNever;
        continue;
      }
      if (idle_since[ix(c)] == kNever) idle_since[ix(c)] = now;
      if (settled[ix(c)] || now - idle_since[ix(c)] < from_seconds(cfg.housekeeper.idle_delay_s))
        continue;
      auto move = housekeeper.propose(c, plan.predicted(), popularity(now));
      if (!move || (move->kind == HousekeepingMove::Kind::Relocate && disc_has_work(move->disc))) {
        settled[ix(c)] = true;
        continue;
      }
      if (move->kind == HousekeepingMove::Kind::Park) {
        const TaskId t = plan.open(Task{.kind = TaskKind::Park});
        low_level.move(t, c, move->park_level, now);
      } else {
        const TaskId t = plan.open(Task{.kind = TaskKind::Relocate, .disc = move->disc});
        Route r{.source = shelf_place(c, move->from_level), .column = c, .to_column = c,
                .shelf = move->to_level};
        low_level.expand(t, r, move->disc, now);
      }
      idle_since[ix(c)] = kNever;
    }
  }

  TimeUs housekeeping_due() const {
    if (!cfg.housekeeper.enabled) return kNever;
    TimeUs due = kNever;
    for (int c = 0; c < cfg.columns; ++c) {
      if (settled[ix(c)] || idle_since[ix(c)] == kNever) continue;
      due = std::min(due, idle_since[ix(c)] + from_seconds(cfg.housekeeper.idle_delay_s));
    }
    return due;
  }

  void after_change(TimeUs now) {
    plan_all(now);
    housekeep(now);
    dispatch(now);
  }

  // -------------------------------------------------------------- requests
  void queue_deliver(RequestRecord& rec, TimeUs now) {
    MacroAction m;
    m.id = next_macro++;
    m.kind = MacroKind::Deliver;
    m.request = rec.status.id;
    m.disc = rec.status.disc;
    m.priority = users.priority(rec.status.user);
    m.created = rec.status.accepted_at;
    const Place w = plan.predicted().where(m.disc);
    m.column = routes.acquiring_column(m.disc, w.kind == PlaceKind::CarouselSlot ? routes.first_column_in_service() : 0);
    if (m.column < 0) m.column = std::max(0, routes.first_column_in_service());
    (void)now;
    rec.macro = m.id;
    planner.add(m);
  }

  void release_post(PostId post, RequestId id) {
    if (post >= 0 && post < cfg.posts && by_post[ix(post)] == id) by_post[ix(post)] = 0;
  }

  void finish_record(std::map<RequestId, RequestRecord>::iterator it) {
    finals.push_back(it->second.status);
    if (finals.size() > kFinalKept) finals.pop_front();
    requests.erase(it);
  }

  // Ends a request: publishes, frees its user and disc (its post stays taken
  // while a stop is still to disconnect it).
  void end_request(std::map<RequestId, RequestRecord>::iterator it, RequestState s,
                   std::string reason, TimeUs now) {
    RequestRecord& rec = it->second;
    publish(rec, s, std::move(reason), now);
    ++ended;
    users.on_ended(rec.status.user);
    user_touched(rec.status.user);
    auto u = by_user.find(rec.status.user);
    if (u != by_user.end() && u->second == rec.status.id) by_user.erase(u);
    if (by_disc[ix(rec.status.disc)] == rec.status.id) by_disc[ix(rec.status.disc)] = 0;
    if (rec.withdrawn) return;  // a later stop releases it
    release_post(rec.status.post, rec.status.id);
    if (rec.task == 0) finish_record(it);
  }

  Rejection reject(RejectReason code, std::string reason) { return Rejection{code, std::move(reason)}; }

  Result<RequestId> play(const PlayRequest& req, TimeUs now) {
    if (req.user.empty() || req.user.size() > 64) return reject(RejectReason::Malformed, "the user name must be 1 to 64 characters");
    if (auto no = users.admit(req.user, now)) {
      user_touched(req.user);
      return *no;
    }
    if (!current.known_disc(req.disc))
      return reject(RejectReason::UnknownDisc, "disc " + std::to_string(req.disc) + " is unknown (the library has discs 0.." +
                                                   std::to_string(cfg.discs - 1) + ")");
    if (req.post < 0 || req.post >= cfg.posts)
      return reject(RejectReason::UnknownPost, "post " + std::to_string(req.post) + " is unknown (posts 0.." +
                                                   std::to_string(cfg.posts - 1) + ")");
    if (auto u = by_user.find(req.user); u != by_user.end())
      return reject(RejectReason::UserListening, "user " + req.user + " already has request " +
                                                     std::to_string(u->second) + " (stop it first)");
    if (RequestId other = by_post[ix(req.post)]; other != 0)
      return reject(RejectReason::PostBusy, "post " + std::to_string(req.post) + " is in use by request " + std::to_string(other));
    if (RequestId other = by_disc[ix(req.disc)]; other != 0) {
      const RequestRecord& o = requests.at(other);
      return reject(RejectReason::DiscBusy, "disc " + std::to_string(req.disc) + " is " +
                                                (o.status.state == RequestState::Playing ? "playing" : "in transit") +
                                                " for request " + std::to_string(other));
    }
    if (faults.uncertain(req.disc))
      return reject(RejectReason::DiscUnavailable, "disc " + std::to_string(req.disc) + "'s whereabouts are uncertain until an audit");
    const Place w = plan.predicted().where(req.disc);
    if (w.kind == PlaceKind::Shelf && !in_service(linear_element(w.column)))
      return reject(RejectReason::DiscUnavailable, "disc " + std::to_string(req.disc) + " is in column " +
                                                       std::to_string(w.column) + ", whose linear element is out of service");
    const RequestId id = next_request++;
    RequestRecord& rec = requests[id];
    rec.status.id = id;
    rec.status.user = req.user;
    rec.status.post = req.post;
    rec.status.disc = req.disc;
    rec.status.accepted_at = now;
    by_user[req.user] = id;
    by_post[ix(req.post)] = id;
    by_disc[ix(req.disc)] = id;
    users.on_accepted(req.user, now);
    user_touched(req.user);
    stats.record(req.disc, now);
    popularity_at = -1;
    // Popularity is weighed within a column, and decay scales every disc
    // alike: only this disc's column may now want a different arrangement.
    if (w.kind == PlaceKind::Shelf) settled[ix(w.column)] = false;
    queue_deliver(rec, now);
    publish(rec, RequestState::Queued, "", now);
    explain_waits(now);
    after_change(now);
    return id;
  }

  // Cancel and abandon: the request ends now; if its disc is on the way, the
  // delivery completes and is stopped at once, so nothing is left half-done.
  Result<RequestId> withdraw(RequestId id, RequestState as, TimeUs now) {
    auto it = requests.find(id);
    if (it == requests.end())
      return reject(RejectReason::UnknownRequest, "request " + std::to_string(id) + " is unknown or has ended");
    RequestRecord& rec = it->second;
    if (rec.status.state == RequestState::Playing)
      return reject(RejectReason::NotCancellable, "request " + std::to_string(id) + " is playing: stop it instead");
    const char* verb = as == RequestState::Abandoned ? "the user gave up waiting" : "cancelled";
    if (rec.macro != 0) {
      planner.remove(rec.macro);
      rec.macro = 0;
      end_request(it, as, verb, now);
    } else if (nothing_sent(rec.task)) {
      // Nothing moved yet: the plan is simply taken back.
      plan.take_back(rec.task);
      rec.task = 0;
      end_request(it, as, verb, now);
    } else {
      rec.withdrawn = true;
      end_request(it, as, verb, now);
    }
    after_change(now);
    return id;
  }

  // Not one action of the task has been sent (none in flight, none done):
  // taking it back leaves the plant exactly as it is.
  bool nothing_sent(TaskId t) const {
    const Task* task = plan.task(t);
    return task != nullptr && !task->started;
  }

  Result<RequestId> stop(const UserId& user, TimeUs now) {
    auto u = by_user.find(user);
    if (u == by_user.end()) return reject(RejectReason::NothingToStop, "user " + user + " has no request to stop");
    auto it = requests.find(u->second);
    const RequestId id = u->second;
    if (it->second.status.state != RequestState::Playing) return withdraw(id, RequestState::Cancelled, now);
    RequestRecord& rec = it->second;
    stop_playing(rec.status.disc, rec.status.player, rec.status.post, now);
    rec.task = 0;
    end_request(it, RequestState::Done, "stopped by the user", now);
    after_change(now);
    return id;
  }

  Result<double> set_priority(const UserId& user, double f, TimeUs now) {
    auto r = users.set_priority(user, f);
    if (std::holds_alternative<Rejection>(r)) return r;
    user_touched(user);
    if (auto u = by_user.find(user); u != by_user.end()) {
      const RequestRecord& rec = requests.at(u->second);
      if (rec.macro != 0)
        if (MacroAction* m = planner.find(rec.macro)) m->priority = f;
    }
    after_change(now);
    return r;
  }

  // --------------------------------------------------- restart and audit
  void restore(const PersistedState& stored, const PlantState& truth, TimeUs now) {
    users.restore(stored.users);
    if (!stored.statistics.empty()) stats.restore(stored.statistics, stored.statistics_reference);
    next_request = std::max<RequestId>(stored.next_request, 1);
    plan.resume_ids_from(stored.next_action);
    for (DiscId d : stored.uncertain) faults.set_uncertain(d, true);
    reconciler.adopt(truth, now);
    for (RequestStatus st : stored.requests) {
      if (is_final(st.state) || !current.known_disc(st.disc) || st.post < 0 || st.post >= cfg.posts) continue;
      next_request = std::max(next_request, st.id + 1);
      RequestRecord& rec = requests[st.id];
      rec.status = st;
      by_user[st.user] = st.id;
      by_post[ix(st.post)] = st.id;
      by_disc[ix(st.disc)] = st.id;
      auto it = requests.find(st.id);
      if (carry_on_in_player(rec, now)) continue;
      if (faults.uncertain(st.disc)) {
        end_request(it, RequestState::Failed, "disc " + std::to_string(st.disc) +
                                                  "'s whereabouts are uncertain after a manager restart", now);
      } else {
        rec.status.player = -1;
        rec.status.playing_at = -1;
        queue_deliver(rec, now);
        publish(rec, RequestState::Queued, "replanned after a manager restart", now);
      }
    }
    recover_orphans(now);
    after_change(now);
  }

  // At a restart, a request whose disc the agents' truth has in a player got
  // that far before the manager died (it heard no end-of-action report since):
  // it is playing if the player plays to its post; otherwise it goes on with
  // what is left of a delivery's tail (load, play, connect), so the disc is
  // not sent home and fetched again. False when it cannot go on from there:
  // then it is planned again like any request on its way.
  bool carry_on_in_player(RequestRecord& rec, TimeUs now) {
    const Place w = current.where(rec.status.disc);
    if (w.kind != PlaceKind::Player) return false;
    const int p = w.index;
    const PostId post = rec.status.post;
    const PlayerMode mode = current.player_mode(p);
    const bool was_playing = rec.status.state == RequestState::Playing;
    if (mode == PlayerMode::Playing && current.post_player(post) == p) {
      rec.status.player = p;
      if (was_playing) publish(rec, RequestState::Playing, "still playing after a manager restart", now);
      else now_playing(rec, "playing after a manager restart", now);
      return true;
    }
    // Planned again: a request that played and no longer does, a player whose
    // mode contradicts its disc, a post still connected to another player
    // (recover_orphans disconnects it before a fresh delivery connects it).
    if (was_playing || mode == PlayerMode::Empty) return false;
    if (const int q = current.post_player(post); q >= 0 && q != p) return false;
    const TaskId t = plan.open(Task{});
    Task& task = *plan.task(t);
    task.kind = TaskKind::Deliver;
    task.request = rec.status.id;
    task.disc = rec.status.disc;
    task.player = p;
    task.post = post;
    task.started = true;  // the disc is out of its shelf: taking it back needs a stop
    std::vector<NodeId> loaded;
    if (mode == PlayerMode::Tray)
      loaded.push_back(low_level.player_action(t, ActionKind::Load, p, task.disc, {}, now));
    if (mode != PlayerMode::Playing) {
      low_level.player_action(t, ActionKind::Play, p, task.disc, loaded, now);
      ++task.to_play;
    }
    if (current.post_player(post) != p) {
      task.connect = low_level.switching(t, ActionKind::Connect, post, p, {}, now);
      ++task.to_play;
    }
    rec.task = t;
    rec.status.player = p;
    publish(rec, RequestState::Executing,
            "player " + std::to_string(p) + ", carried on after a manager restart", now);
    return true;
  }

  AuditReport audit(const PlantState& truth, bool repair, TimeUs now) {
    AuditReport report = reconciler.audit(truth, repair, now);
    if (repair) {
      recover_orphans(now);
      after_change(now);
    }
    return report;
  }

  PersistedState persisted(TimeUs now) const {
    PersistedState p;
    p.plant = current;
    for (const auto& [id, r] : requests)
      if (!is_final(r.status.state)) p.requests.push_back(r.status);
    p.users = users.records();
    p.statistics = stats.raw();
    p.statistics_reference = stats.reference_time();
    p.next_request = next_request;
    p.next_action = plan.net().next_id();
    p.uncertain = faults.uncertain_discs();
    (void)now;
    return p;
  }
};

// ------------------------------------------------------------------ Manager
Manager::Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now)
    : Manager(cfg, out, now, PlantState::initial(cfg)) {}

Manager::Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now, PlantState initial)
    : impl_(std::make_unique<Impl>(cfg, out, now, std::move(initial))) {}

Manager::Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now, const PersistedState& stored,
                 const PlantState& agents_truth)
    : Manager(cfg, out, now, stored.plant) {
  impl_->restore(stored, agents_truth, now);
}

Manager::~Manager() = default;

AuditReport Manager::audit(const PlantState& agents_truth, bool repair, TimeUs now) {
  return impl_->audit(agents_truth, repair, now);
}

PersistedState Manager::persisted(TimeUs now) const { return impl_->persisted(now); }

Result<RequestId> Manager::play(const PlayRequest& r, TimeUs now) { return impl_->play(r, now); }
Result<RequestId> Manager::stop(const UserId& u, TimeUs now) { return impl_->stop(u, now); }
Result<RequestId> Manager::cancel(RequestId id, TimeUs now) {
  return impl_->withdraw(id, RequestState::Cancelled, now);
}
Result<RequestId> Manager::abandon(RequestId id, TimeUs now) {
  return impl_->withdraw(id, RequestState::Abandoned, now);
}
Result<double> Manager::set_priority(const UserId& u, double f, TimeUs now) {
  return impl_->set_priority(u, f, now);
}

void Manager::on_report(const ActionReport& r, TimeUs now) { impl_->on_report(r, now); }

void Manager::on_agent_alive(AgentId a, bool alive, TimeUs now) {
  if (alive) {
    impl_->bring_in(a, OutOfService::Dead, now);
  } else {
    // First its action in flight, which will never be reported: a fault of
    // unknown outcome that makes its disc uncertain (so its request fails
    // with the reason rather than being planned again for a disc nobody can
    // promise); then the rest of its work goes back to the planner.
    for (const NetNode& n : impl_->executor.in_flight_on(a)) {
      impl_->executor.release(a);
      impl_->fault(n, "agent died during the action", true, now);
    }
    impl_->take_out(a, OutOfService::Dead, "its process is gone (liveliness lost)", now);
  }
  impl_->after_change(now);
}

void Manager::set_in_service(AgentId a, bool in, TimeUs now) {
  if (in) impl_->bring_in(a, OutOfService::Operator, now);
  else impl_->take_out(a, OutOfService::Operator, "taken out for maintenance", now);
  impl_->after_change(now);
}

void Manager::tick(TimeUs now) {
  impl_->check_timeouts(now);
  impl_->after_change(now);
}

TimeUs Manager::next_wakeup() const {
  return std::min(impl_->housekeeping_due(), impl_->executor.next_deadline());
}

const PlantConfig& Manager::config() const { return impl_->cfg; }
const PlantState& Manager::current_state() const { return impl_->current; }
PlantState Manager::virtual_state() const { return impl_->plan.virtual_state(); }
const PlantState& Manager::predicted_state() const { return impl_->plan.predicted(); }

const RequestStatus* Manager::request(RequestId id) const {
  if (auto it = impl_->requests.find(id); it != impl_->requests.end()) return &it->second.status;
  for (const auto& s : impl_->finals)
    if (s.id == id) return &s;
  return nullptr;
}

std::vector<RequestStatus> Manager::requests() const {
  std::vector<RequestStatus> out;
  for (const auto& [id, r] : impl_->requests)
    if (!is_final(r.status.state)) out.push_back(r.status);
  return out;
}

ManagerSnapshot Manager::snapshot() const {
  ManagerSnapshot s;
  for (const auto& [id, r] : impl_->requests) {
    if (r.status.state == RequestState::Playing) ++s.playing;
    else if (!is_final(r.status.state)) ++s.queued;
  }
  s.served = impl_->served;
  s.ended = impl_->ended;
  s.wait_mean_s = impl_->served == 0 ? 0.0 : impl_->wait_sum_s / static_cast<double>(impl_->served);
  s.net_actions = impl_->plan.net().size();
  s.pending_macros = impl_->planner.size();
  s.in_flight = impl_->plan.net().in_flight();
  return s;
}

std::vector<double> Manager::popularity(TimeUs now) const { return impl_->stats.weights(now); }

bool Manager::agent_in_service(AgentId a) const { return impl_->in_service(a); }
std::string Manager::agent_out_of_service_why(AgentId a) const { return impl_->service.why(a); }

}  // namespace mhm::core
