#include "mhm/manager_dds/manager_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mhm/core/human_units.hpp"
#include "mhm/manager_dds/request_handler.hpp"
#include "mhm/manager_dds/snapshot.hpp"
#include "mhm/wire/convert.hpp"

namespace mhm::manager_dds {

ManagerService::ManagerService(const core::PlantConfig& cfg, WireSink& sink, ServiceOptions options, StoreStart store)
    : options_(options),
      sink_(sink),
      config_(cfg),
      store_(std::move(store)),
      truth_(cfg),
      agents_(cfg, options.self, options.lease) {
  if (!(options_.time_scale > 0.0)) throw std::invalid_argument("time_scale must be positive");
  started_core_ = core_time(wall_clock());
  if (!store_.store) {
    manager_ = std::make_unique<core::Manager>(cfg, static_cast<core::ManagerOutputs&>(*this), core_time(wall_clock()));
    mark_agents_unknown(core_time(wall_clock()));
    return;
  }
  store_outputs_ = std::make_unique<store::StoreOutputs>(static_cast<core::ManagerOutputs&>(*this), *store_.store);
  for (const auto& given : store_.store->replies()) replies_.add(from_given(given));
  if (!store_.stored) start_fresh(wall_clock());  // a new store; else restart() once the agents are heard
}

ManagerService::~ManagerService() = default;

TimeUs ManagerService::core_time(TimeUs wall_now) const {
  return static_cast<TimeUs>(static_cast<double>(wall_now) * options_.time_scale);
}

TimeUs ManagerService::wall_time(TimeUs core_now) const {
  if (core_now == core::kNever) return core::kNever;
  return static_cast<TimeUs>(std::ceil(static_cast<double>(core_now) / options_.time_scale));
}

TimeUs ManagerService::wall_clock() const {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void ManagerService::run() {
  if (restarting()) wait_for_agents();
  for (;;) {
    const TimeUs wall = wall_clock();
    const TimeUs deadline = next_deadline(wall);
    const auto steady = Clock::now();
    const auto until = deadline == core::kNever
                           ? steady + std::chrono::hours(24 * 365)
                           : steady + std::chrono::microseconds(std::max<TimeUs>(0, deadline - wall));
    // Silence is judged only after every queued fact is handled (below).
    if (auto event = queue_.pop_until(std::min(until, agents_.next_deadline()))) {
      if (!handle(event->event, wall_clock(), event->at)) return;
      // Drain what arrived meanwhile before planning timers, so a burst of
      // reports is handled in order without a tick between each.
      while (auto more = queue_.try_pop()) {
        if (!handle(more->event, wall_clock(), more->at)) return;
      }
    }
    on_time(wall_clock());
  }
}

bool ManagerService::handle(const ManagerEvent& event, TimeUs wall_now, Clock::time_point arrived) {
  if (std::holds_alternative<RoleRequest>(event) || std::holds_alternative<wire::Hint>(event))
    cause_ = Cause{&request_latency_, arrived};
  else if (std::holds_alternative<wire::Report>(event))
    cause_ = Cause{&report_latency_, arrived};
  const bool go_on = handle(event, wall_now);
  cause_.reset();  // what it did not lead to at once is not its latency
  return go_on;
}

bool ManagerService::handle(const ManagerEvent& event, TimeUs wall_now) {
  now_wall_ = wall_now;
  const TimeUs now = core_time(wall_now);
  if (std::holds_alternative<Shutdown>(event)) return false;
  if (std::holds_alternative<StatusHeard>(event) || std::holds_alternative<StatusLost>(event) ||
      std::holds_alternative<CommandReaderMatch>(event) || std::holds_alternative<ReportWriterMatch>(event)) {
    // Heard when handled: a status still queued is not silence.
    on_fact(event, Clock::now());
    return true;
  }
  changed_ = true;
  if (restarting()) {
    deferred_.push_back(event);
  } else if (const auto* request = std::get_if<RoleRequest>(&event)) {
    handle_request_event(*request, now);
  } else if (const auto* hint = std::get_if<wire::Hint>(&event)) {
    answer_once(hint->client().to_string(), hint->seq(), now, [&] { return handle_hint(*manager_, *hint, now); });
  } else if (const auto* report = std::get_if<wire::Report>(&event)) {
    call(now, [&] { on_report(*report); });
  }
  return true;
}

// Not in service until seen; that an agent not yet seen is out is no news,
// so the core's notes of it are not logged.
void ManagerService::mark_agents_unknown(TimeUs now) {
  if (!options_.agents_start_unknown) return;
  quiet_ = true;
  for (const core::AgentId a : all_agents(config_)) manager_->on_agent_alive(a, false, now);
  quiet_ = false;
  spdlog::info("{} agents not yet seen: each enters service once ready", all_agents(config_).size());
}

void ManagerService::on_fact(const ManagerEvent& event, Clock::time_point steady_now) {
  std::vector<Readiness> changes;
  if (const auto* heard = std::get_if<StatusHeard>(&event)) {
    // Kept for a restart and an audit; not in the snapshot, so no new one
    // for it (every agent refreshes its status each fifth of its lease).
    if (auto why = truth_.saw(heard->status)) spdlog::warn("ignored an agent status: {}", *why);
    const bool first = agents_.never_seen(heard->agent);
    changes = agents_.saw_status(heard->participant, heard->agent, heard->matched, steady_now);
    if (first) spdlog::debug("{} seen for the first time", core::to_string(heard->agent));
    // Its word on an action that waited while it was silent.
    if (!restarting() && manager_->awaits_word(heard->agent)) {
      const core::AgentReturn word = truth_.take_return(heard->agent);
      call(core_time(now_wall_), [&] { manager_->on_agent_status(heard->agent, word, core_time(now_wall_)); });
    }
  } else if (const auto* lost = std::get_if<StatusLost>(&event)) {
    changes = agents_.status_lost(lost->participant);
  } else if (const auto* command = std::get_if<CommandReaderMatch>(&event)) {
    changes = agents_.command_reader(command->participant, command->partition, command->matched);
  } else if (const auto* report = std::get_if<ReportWriterMatch>(&event)) {
    changes = agents_.report_writer(report->participant, report->matched);
  }
  on_readiness(changes, now_wall_);
}

void ManagerService::on_readiness(const std::vector<Readiness>& changes, TimeUs wall_now) {
  if (changes.empty()) return;
  changed_ = true;
  if (restarting()) {
    deferred_readiness_.insert(deferred_readiness_.end(), changes.begin(), changes.end());
    return;
  }
  const TimeUs now = core_time(wall_now);
  const std::size_t agents = all_agents(config_).size();
  for (const Readiness& r : changes) {
    // Not "back" in service the first time: the core's note of it is no news.
    const bool first_entry = r.ready && entered_.insert(r.agent).second;
    if (first_entry)
      spdlog::debug("{} is alive: in service ({} of {})", core::to_string(r.agent), entered_.size(), agents);
    else
      spdlog::info("{} is {}", core::to_string(r.agent), r.ready ? "alive" : "gone");
    quiet_ = first_entry;
    const core::AgentReturn back = r.ready ? truth_.take_return(r.agent) : core::AgentReturn{};
    call(now, [&] { manager_->on_agent_alive(r.agent, r.ready, now, back); });
    quiet_ = false;
    if (first_entry && entered_.size() == agents)
      spdlog::info("{} every agent in service ({})", since_started(now), agents);
  }
}

void ManagerService::on_report(const wire::Report& report) {
  const auto converted = wire::from_wire(report, manager_->config());
  const auto* received = wire::value(converted);
  if (!received) {
    spdlog::warn("ignored a malformed report: {}", wire::error(converted));
    return;
  }
  truth_.ended(received->report.agent, received->report.id);
  manager_->on_report(received->report, core_time(now_wall_));
}

void ManagerService::on_time(TimeUs wall_now, Clock::time_point steady_now) {
  now_wall_ = wall_now;
  const TimeUs now = core_time(wall_now);
  if (restarting()) return;
  on_readiness(agents_.judge(steady_now), wall_now);
  // Told when it starts, at most every 10 s: a loaded host stalls often.
  if (agents_.host_suspected() && !host_stalled_ && steady_now - stall_told_ >= std::chrono::seconds(10)) {
    stall_told_ = steady_now;
    host_stalled_ = true;
    spdlog::warn("several agents silent together: the host or the network stalls; their verdict waits up to {} s",
                 AgentDirectory::kHostStallLeases * options_.lease.count() / 1000.0);
  } else if (!agents_.host_suspected() && host_stalled_) {
    host_stalled_ = false;
    spdlog::info("the agents are heard again");
  }
  // An agent that stays out of service for a missing link says which.
  for (const auto& why : agents_.overdue(steady_now, std::chrono::seconds(5))) spdlog::warn("{}", why);
  if (manager_->next_wakeup() <= now) call(now, [&] { manager_->tick(now); });
  forget_old(wall_now);
  const bool due_on_change = changed_ && wall_now - last_snapshot_wall_ >= options_.snapshot_min_interval_us;
  const bool due_periodic = last_snapshot_wall_ < 0 || wall_now - last_snapshot_wall_ >= options_.snapshot_period_us;
  if (due_on_change || due_periodic) publish_snapshot(wall_now);
}

TimeUs ManagerService::next_deadline(TimeUs wall_now) const {
  if (restarting()) return wall_now;
  TimeUs deadline = wall_time(manager_->next_wakeup());
  const TimeUs snapshot_due =
      last_snapshot_wall_ < 0
          ? wall_now
          : last_snapshot_wall_ + (changed_ ? options_.snapshot_min_interval_us : options_.snapshot_period_us);
  deadline = std::min(deadline, snapshot_due);
  if (!finished_.empty()) deadline = std::min(deadline, finished_.front().at_wall + options_.forget_after_us);
  return deadline;
}

void ManagerService::send(const core::Action& command) {
  changed_ = true;
  sink_.command(wire::to_wire(command));
  if (cause_) {
    // Written, with the store's commit before it: what a device waits for.
    cause_->window->add(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - cause_->at).count());
    cause_.reset();
  }
}

void ManagerService::publish(const core::RequestStatus& status) {
  changed_ = true;
  const wire::RequestStatus sample = wire::to_wire(status);
  sink_.request_status(sample);
  if (core::is_final(status.state)) finished_.push_back({now_wall_, sample});
}

void ManagerService::note(TimeUs now, const std::string& text) {
  if (quiet_) return;
  spdlog::info("{} {}", since_started(now), text);
}

// A time passed in just before the clock read at construction is the start.
std::string ManagerService::since_started(TimeUs core_now) const {
  return core::since_start(std::max<TimeUs>(0, core_now - started_core_));
}

void ManagerService::publish_snapshot(TimeUs wall_now) {
  const auto starting = [this](core::AgentId a) -> std::optional<std::string> {
    if (agents_.never_seen(a)) return wire::kNotYetSeen;
    if (!entered_.count(a)) return wire::kNotYetInService;
    return std::nullopt;
  };
  wire::PlantSnapshot s = make_snapshot(*manager_, core_time(wall_now), starting);
  // Told to the agents themselves: one that hears this while its own links
  // look matched has a one-sided link (Agent, ManagerLinkWatch).
  for (const core::AgentId a : all_agents(config_))
    if (entered_.count(a) && !agents_.ready(a)) s.lost().push_back(wire::to_wire(a));
  const auto latency = [](const LatencyWindow& w) {
    wire::DispatchLatency l;
    l.samples(w.samples());
    l.p50_us(w.percentile(0.5));
    l.p99_us(w.percentile(0.99));
    return l;
  };
  s.request_to_command(latency(request_latency_));
  s.report_to_command(latency(report_latency_));
  sink_.snapshot(s);
  last_snapshot_wall_ = wall_now;
  changed_ = false;
}

void ManagerService::forget_old(TimeUs wall_now) {
  const auto too_old = [&] { return wall_now - finished_.front().at_wall >= options_.forget_after_us; };
  while (!finished_.empty() && (finished_.size() > options_.max_remembered || too_old())) {
    sink_.forget_request(finished_.front().status);
    finished_.pop_front();
  }
}

}  // namespace mhm::manager_dds
