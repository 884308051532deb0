// The Motion and Housekeeping Manager: requests in, commands out.
//
// Flow (paper, Fig. 1): a request becomes a macro action in the list of the
// linear element of its disc's column (high-level planner). Whenever a
// gripper has nothing left to start, the least macro action of its list is
// expanded into elementary actions in the procedural net (low-level planner),
// choosing player, shelf, carousel slot and angle from the predicted state.
// The executor sends every action whose parents are done and matches the
// end-of-action reports, which update the current state. Manager::Impl only
// wires the parts and says, after every change, what runs next.

#include "mhm/core/manager.hpp"

#include <algorithm>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/executor.hpp"
#include "mhm/core/fault_policy.hpp"
#include "mhm/core/fault_response.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/homing.hpp"
#include "mhm/core/housekeeper.hpp"
#include "mhm/core/housekeeping_schedule.hpp"
#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/prefetcher.hpp"
#include "mhm/core/reconciler.hpp"
#include "mhm/core/request_book.hpp"
#include "mhm/core/route.hpp"
#include "mhm/core/route_estimator.hpp"
#include "mhm/core/statistics.hpp"
#include "mhm/core/timing.hpp"
#include "mhm/core/users.hpp"

namespace mhm::core {

struct Manager::Impl {
  Impl(const PlantConfig& c, ManagerOutputs& o, PlantState initial)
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
        routes(cfg, timing, plan, service, faults, housekeeper, popularity_of()),
        reconciler(current, plan, faults, out),
        prefetcher(cfg, plan, low_level, service,
                   {.column_idle = [this](int col) { return schedule.column_idle(col); },
                    .deliveries_waiting = [this](int col) { return planner.has_pending(col, MacroKind::Deliver); },
                    .disc_free = [this](DiscId d) { return !faults.uncertain(d) && !homing.has_work(d, book); },
                    .send_home = [this](TimeUs at) { homing.recover(book, at); }}),
        homing(cfg, out, planner, plan, low_level, routes, faults, &prefetcher.book()),
        book(cfg, out, users, stats, planner, plan, low_level, routes, faults, service, homing),
        response(cfg.planner, out, faults, service, plan, executor, book, homing),
        schedule(cfg, housekeeper, planner, plan, executor, service, low_level, popularity_of()) {}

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
  Prefetcher prefetcher;
  Homing homing;
  RequestBook book;
  FaultResponse response;
  HousekeepingSchedule schedule;
  std::function<const std::vector<double>&(TimeUs)> popularity_of() {
    return [this](TimeUs now) -> const std::vector<double>& { return stats.weights_at(now); };
  }

  // A request call refused changes nothing; one accepted is a change.
  template <class T>
  Result<T> then_plan(Result<T> r, TimeUs now) {
    if (std::holds_alternative<T>(r)) after_change(now);
    return r;
  }

  // After every change: speculative work first (it yields to the requests
  // plan_all then commits, and fetches ahead only for a column nothing real
  // waits for), commit what grippers can take, housekeep idle columns, send
  // what can start.
  void after_change(TimeUs now) {
    prefetcher.step(now);
    plan_all(now);
    schedule.run(now, [this](DiscId d) { return homing.has_work(d, book); });
    executor.dispatch(now, [&](const Task& task) { book.executing(task, now); });
  }

  // A gripper takes its next macro action once nothing of its own is left to
  // start: the decision is made as late as possible, with the most requests
  // known, from the predicted state where its current work leaves it.
  void plan_all(TimeUs now) {
    bool progress = true;
    while (progress) {
      progress = false;
      for (int c = 0; c < cfg.columns; ++c) {
        const AgentId le = linear_element(c);
        if (!service.in_service(le) || plan.net().waiting_on(le) != 0 || planner.pending(c).empty()) continue;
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
    const TaskId t = plan.open(Task{.request = m.request, .disc = m.disc});
    Task& task = *plan.task(t);
    if (m.kind == MacroKind::Deliver) {
      task.kind = TaskKind::Deliver;
      task.player = r.player;
      book.assigned(m, r, t, now);
    } else {
      task.kind = m.kind == MacroKind::Return ? TaskKind::Return : TaskKind::Stow;
    }
    low_level.expand(t, r, m.disc, now);
  }

  void on_report(const ActionReport& r, TimeUs now) {
    auto accepted = executor.accept(r);
    if (const auto* ignored = std::get_if<std::string>(&accepted)) return out.note(now, *ignored);
    const NetNode n = std::get<NetNode>(std::move(accepted));
    if (!r.ok) {
      response.fault(n, r.reason.empty() ? "failed" : r.reason, false, now);
    } else {
      faults.on_success(n.action);
      if (auto err = current.apply(n.action))
        out.note(now, "report of " + to_string(n.action.agent) + " contradicts the manager's state: " + *err);
      else if (n.action.disc != kNoDisc && (n.action.kind == ActionKind::Pick || n.action.kind == ActionKind::Place))
        out.disc_moved(n.action.disc, current.where(n.action.disc));
      if (const auto playing = plan.complete(n.action.id)) book.reached_playing(*playing, now);
      schedule.reported(n.action.agent);
    }
    after_change(now);
  }

  void restore(const PersistedState& stored, const PlantState& truth, TimeUs now) {
    users.restore(stored.users);
    if (!stored.statistics.empty()) stats.restore(stored.statistics, stored.statistics_reference);
    plan.resume_ids_from(stored.next_action);
    for (DiscId d : stored.uncertain) faults.set_uncertain(d, true);
    reconciler.adopt(truth, now);
    book.restore(stored, now);
    homing.recover(book, now);
    after_change(now);
  }
};

// ------------------------------------------------------------------ Manager
Manager::Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now)
    : Manager(cfg, out, now, PlantState::initial(cfg)) {}

Manager::Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs /*now*/, PlantState initial)
    : impl_(std::make_unique<Impl>(cfg, out, std::move(initial))) {}

Manager::Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now, const PersistedState& stored,
                 const PlantState& agents_truth)
    : Manager(cfg, out, now, stored.plant) {
  impl_->restore(stored, agents_truth, now);
}

Manager::~Manager() = default;

AuditReport Manager::audit(const PlantState& agents_truth, bool repair, TimeUs now) {
  AuditReport report = impl_->reconciler.audit(agents_truth, repair, now);
  if (repair) {
    impl_->homing.recover(impl_->book, now);
    impl_->after_change(now);
  }
  return report;
}

PersistedState Manager::persisted(TimeUs /*now*/) const {
  PersistedState p;
  p.plant = impl_->current;
  p.requests = impl_->book.open();
  p.users = impl_->users.records();
  p.statistics = impl_->stats.raw();
  p.statistics_reference = impl_->stats.reference_time();
  p.next_request = impl_->book.next_id();
  p.next_action = impl_->plan.net().next_id();
  p.uncertain = impl_->faults.uncertain_discs();
  return p;
}

Result<RequestId> Manager::play(const PlayRequest& r, TimeUs now) {
  auto id = impl_->book.play(r, now);
  if (std::holds_alternative<RequestId>(id)) {
    // Its disc fetched ahead from a hint: the request goes on from where it is.
    int fetched_to = -1;
    if (const auto t = impl_->prefetcher.take_over(r.disc, std::get<RequestId>(id), r.post, fetched_to, now))
      impl_->book.ride(std::get<RequestId>(id), *t, fetched_to, now);
    impl_->schedule.requested(r.disc);
    impl_->after_change(now);
  }
  return id;
}

Result<std::string> Manager::hint(const Hint& h, TimeUs now) {
  const bool disqualified = !h.user.empty() && impl_->users.disqualified(h.user, now);
  if (auto no = impl_->prefetcher.book().admit(h, disqualified, now)) return *no;
  impl_->after_change(now);
  return impl_->prefetcher.outcome(h.disc);
}

const HintCounts& Manager::hint_counts() const { return impl_->prefetcher.book().counts(); }

Result<RequestId> Manager::stop(const UserId& u, TimeUs now) { return impl_->then_plan(impl_->book.stop(u, now), now); }
Result<RequestId> Manager::cancel(RequestId id, TimeUs now) {
  return impl_->then_plan(impl_->book.withdraw(id, RequestState::Cancelled, now), now);
}
Result<RequestId> Manager::abandon(RequestId id, TimeUs now) {
  return impl_->then_plan(impl_->book.withdraw(id, RequestState::Abandoned, now), now);
}
Result<double> Manager::set_priority(const UserId& u, double f, TimeUs now) {
  return impl_->then_plan(impl_->book.set_priority(u, f), now);
}

void Manager::on_report(const ActionReport& r, TimeUs now) { impl_->on_report(r, now); }

void Manager::on_agent_alive(AgentId a, bool alive, TimeUs now, const AgentReturn& back) {
  if (alive) {
    // Its word on its action first, while it is still out of service: the
    // plan goes on from what it did before new work reaches it.
    if (const auto ended = impl_->response.heard_from(a, back, now)) impl_->on_report(*ended, now);
    impl_->response.bring_in(a, OutOfService::Dead, now);
  } else
    impl_->response.agent_lost(a, now);
  impl_->after_change(now);
}

void Manager::on_agent_status(AgentId a, const AgentReturn& status, TimeUs now) {
  if (!impl_->response.awaits_word(a)) return;
  if (const auto ended = impl_->response.heard_from(a, status, now)) impl_->on_report(*ended, now);
  impl_->after_change(now);
}

bool Manager::awaits_word(AgentId a) const { return impl_->response.awaits_word(a); }

void Manager::set_in_service(AgentId a, bool in, TimeUs now) {
  if (in)
    impl_->response.bring_in(a, OutOfService::Operator, now);
  else
    impl_->response.take_out(a, OutOfService::Operator, "taken out for maintenance", now);
  impl_->after_change(now);
}

void Manager::tick(TimeUs now) {
  impl_->response.time_out(now);
  impl_->after_change(now);
}

TimeUs Manager::next_wakeup() const {
  return std::min({impl_->schedule.due(), impl_->executor.next_deadline(), impl_->prefetcher.book().next_expiry()});
}

const PlantConfig& Manager::config() const { return impl_->cfg; }
const PlantState& Manager::current_state() const { return impl_->current; }
PlantState Manager::virtual_state() const { return impl_->plan.virtual_state(); }
const PlantState& Manager::predicted_state() const { return impl_->plan.predicted(); }
const RequestStatus* Manager::request(RequestId id) const { return impl_->book.status(id); }
std::vector<RequestStatus> Manager::requests() const { return impl_->book.open(); }

ManagerSnapshot Manager::snapshot() const {
  ManagerSnapshot s;
  impl_->book.count(s);
  s.net_actions = impl_->plan.net().size();
  s.pending_macros = impl_->planner.size();
  s.in_flight = impl_->plan.net().in_flight();
  return s;
}

std::vector<double> Manager::popularity(TimeUs now) const { return impl_->stats.weights(now); }

bool Manager::agent_in_service(AgentId a) const { return impl_->service.in_service(a); }
std::string Manager::agent_out_of_service_why(AgentId a) const { return impl_->service.why(a); }

}  // namespace mhm::core
