// ManagerService with a store: the start on a new or a stored state, the
// restart's wait for the agents, and the audit.
#include <spdlog/spdlog.h>

#include <utility>

#include "mhm/core/human_units.hpp"
#include "mhm/manager_dds/manager_service.hpp"
#include "mhm/manager_dds/protocol.hpp"
#include "mhm/manager_dds/request_handler.hpp"

namespace mhm::manager_dds {

void ManagerService::start_fresh(TimeUs wall_now) {
  const TimeUs now = core_time(wall_now);
  store_outputs_->begin();
  manager_ = std::make_unique<core::Manager>(config_, *store_outputs_, now);
  mark_agents_unknown(now);  // in service once seen, as without a store
  if (auto e = store_outputs_->end(*manager_, now)) store_failed(*e);
  spdlog::info("store {}: new, the factory layout", store_.store->path());
}

void ManagerService::restart(TimeUs wall_now) {
  if (!restarting()) return;
  const TimeUs now = core_time(wall_now);
  const core::PlantState truth = truth_.truth(store_.stored->plant);
  spdlog::info("store {}: restarting with {} request(s) in progress; {} of {} agents heard", store_.store->path(),
               store_.stored->requests.size(), truth_.heard(), truth_.agent_count());
  store_outputs_->begin();
  manager_ = std::make_unique<core::Manager>(config_, *store_outputs_, now, *store_.stored, truth);
  if (auto e = store_outputs_->end(*manager_, now)) store_failed(*e);
  store_.stored.reset();
  // What arrived meanwhile, in order; an agent not heard from is taken for
  // dead until its status comes (the liveliness events then bring it back).
  // Readiness first: the core's agents as the directory has them meanwhile.
  on_readiness(std::exchange(deferred_readiness_, {}), wall_now);
  while (!deferred_.empty()) {
    const ManagerEvent e = std::move(deferred_.front());
    deferred_.pop_front();
    handle(e, wall_now);
  }
}

void ManagerService::wait_for_agents() {
  const TimeUs until = wall_clock() + options_.restart_wait_us;
  while (!truth_.settled()) {
    const TimeUs wall = wall_clock();
    if (wall >= until) break;
    const auto deadline = Clock::now() + std::chrono::microseconds(until - wall);
    auto event = queue_.pop_until(deadline);
    if (!event) break;
    if (std::holds_alternative<Shutdown>(event->event)) {
      post(Shutdown{});  // for run() to see once restarted
      break;
    }
    handle(event->event, wall_clock());
  }
  restart(wall_clock());
  spdlog::info("serving again after {}", core::duration_text_us(wall_clock() - (until - options_.restart_wait_us)));
}

void ManagerService::handle_request_event(const RoleRequest& in, TimeUs now) {
  const wire::UserRequest& request = in.request;
  // Before anything else, the audit too: the permissions may let a role
  // write requests at all, never choose their kinds.
  if (auto refused = not_permitted(request, in.role)) {
    spdlog::warn("refused a request from {}: {}", request.client().to_string(), refused->reason().to_string());
    sink_.reply(*refused);
    return;
  }
  if (request.kind() == static_cast<std::uint8_t>(RequestKind::Audit)) {
    if (const auto* given = replies_.find(request.client().to_string(), request.seq())) return sink_.reply(*given);
    const wire::UserReply reply = audit(request, now);
    replies_.add(reply);  // an audit changes only what a second one would find again: not stored
    sink_.reply(reply);
    return;
  }
  answer_once(request.client().to_string(), request.seq(), now,
              [&] { return handle_request(*manager_, request, now); });
}

void ManagerService::answer_once(const std::string& client, std::uint64_t seq, TimeUs now,
                                 const std::function<wire::UserReply()>& produce) {
  if (const auto* given = replies_.find(client, seq)) {
    spdlog::debug("{}#{} sent again: answered as before", client, seq);
    sink_.reply(*given);
    return;
  }
  // The reply leaves after the commit, like the statuses the call published.
  wire::UserReply reply;
  call(now, [&] {
    reply = produce();
    remember(reply);
  });
  sink_.reply(reply);
}

void ManagerService::remember(const wire::UserReply& reply) {
  replies_.add(reply);
  if (store_outputs_) store_outputs_->store().reply_given(to_given(reply));
}

wire::UserReply ManagerService::audit(const wire::UserRequest& request, TimeUs now) {
  wire::UserReply reply;
  reply.client(request.client());
  reply.seq(request.seq());
  // The agents' truth over what the manager believes: a part no agent has
  // reported stays as the manager has it, and so does the part of an agent
  // whose latest status is older than its latest report (the difference
  // would be no fault, and a repair would undo the report).
  const auto behind = truth_.behind();
  const core::PlantState truth = truth_.truth(manager_->current_state(), behind);
  core::AuditReport report;
  call(now, [&] { report = manager_->audit(truth, true, now); });
  std::string not_compared;
  for (const core::AgentId a : behind)
    not_compared +=
        core::to_string(a) + ": not compared, its latest status is older than its latest report (audit again)\n";
  reply.ok(true);
  reply.text(report.text() + not_compared + std::to_string(truth_.heard()) + " of " +
             std::to_string(truth_.agent_count()) + " agents reported\n");
  spdlog::info("audit: {} difference(s), {} skipped", report.differences.size(), report.skipped.size());
  return reply;
}

void ManagerService::store_failed(const store::StoreError& e) {
  // Serving goes on from memory; the next commit writes everything again.
  spdlog::error("store: {}", e.message);
}

}  // namespace mhm::manager_dds
