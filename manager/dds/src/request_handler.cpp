#include "mhm/manager_dds/request_handler.hpp"

#include <cmath>
#include <type_traits>

namespace mhm::manager_dds {
namespace {

bool needs_user(RequestKind k) {
  return k == RequestKind::Play || k == RequestKind::Stop || k == RequestKind::Priority;
}

std::optional<std::string> malformed_play(const wire::UserRequest& r) {
  // An id past the plant's end is a valid question with a clear answer from
  // the core (unknown disc, unknown post); a negative one is garbage.
  if (r.disc() < 0) return "disc " + std::to_string(r.disc()) + " is not a disc number";
  if (r.post() < 0) return "post " + std::to_string(r.post()) + " is not a post number";
  return std::nullopt;
}

std::optional<std::string> malformed_service(const wire::UserRequest& r, const core::PlantConfig& cfg) {
  core::AgentId agent;
  if (!core::parse_agent(r.agent().to_string(), agent)) return "'" + r.agent().to_string() + "' names no agent";
  const bool in_plant = [&] {
    switch (agent.kind) {
      case core::AgentKind::LinearElement:
        return agent.index >= 0 && agent.index < cfg.columns;
      case core::AgentKind::Player:
        return agent.index >= 0 && agent.index < cfg.players();
      default:
        return agent.index == 0;
    }
  }();
  if (!in_plant) return "the plant has no agent " + r.agent().to_string();
  return std::nullopt;
}

template <class Sample>
wire::UserReply reply_to(const Sample& r) {
  wire::UserReply reply;
  reply.client(r.client());
  reply.seq(r.seq());
  return reply;
}

void reject(wire::UserReply& reply, core::RejectReason code, const std::string& reason) {
  reply.ok(false);
  reply.code(static_cast<std::uint8_t>(code));
  reply.reason(reason);
}

// Fills the reply from a core Result: the value on success, the rejection otherwise.
template <class T>
void fill(wire::UserReply& reply, const core::Result<T>& result) {
  if (const auto* rejection = std::get_if<core::Rejection>(&result)) {
    reject(reply, rejection->code, rejection->reason);
    return;
  }
  reply.ok(true);
  const T& value = std::get<T>(result);
  if constexpr (std::is_same_v<T, core::RequestId>) {
    reply.request_id(value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    reply.text(value);
  } else {
    reply.text(std::to_string(value));
  }
}

void dispatch(core::Manager& m, const wire::UserRequest& r, core::TimeUs now, wire::UserReply& reply) {
  switch (static_cast<RequestKind>(r.kind())) {
    case RequestKind::Play:
      fill(reply, m.play(core::PlayRequest{r.user().to_string(), r.post(), r.disc()}, now));
      return;
    case RequestKind::Stop:
      fill(reply, m.stop(r.user().to_string(), now));
      return;
    case RequestKind::Cancel:
      fill(reply, m.cancel(r.request_id(), now));
      return;
    case RequestKind::Priority:
      fill(reply, m.set_priority(r.user().to_string(), r.factor(), now));
      return;
    case RequestKind::Service: {
      core::AgentId agent;
      core::parse_agent(r.agent().to_string(), agent);
      m.set_in_service(agent, r.in_service(), now);
      reply.ok(true);
      reply.text(r.agent().to_string() + (r.in_service() ? " in service" : " out of service"));
      return;
    }
    case RequestKind::Audit:
      // The audit belongs to the store and reconciliation work.
      reject(reply, core::RejectReason::Malformed, "audit is not available in this manager");
      return;
  }
}

}  // namespace

// Names travel as string<64>, and Fast DDS cuts a longer string from a
// writer whose type has it unbounded (another vendor's DDS matches by type
// name alone) to the bound without a word: two users would become one, a
// reply would go to a client name nobody has. A name at the bound may be
// such a cut, so a name is at most one character short of it.
constexpr std::size_t kWireName = 64;

std::optional<std::string> name_past_bound(const char* what, std::size_t size) {
  if (size < kWireName) return std::nullopt;
  return std::string("the ") + what + " name has " + std::to_string(kWireName) +
         " characters or more (the wire's bound is " + std::to_string(kWireName) +
         ", and a longer name is cut to it): at most " + std::to_string(kWireName - 1);
}

std::optional<std::string> malformed(const wire::UserRequest& r, const core::PlantConfig& cfg) {
  if (auto why = name_past_bound("client", r.client().size())) return why;
  if (auto why = name_past_bound("user", r.user().size())) return why;
  if (r.kind() > kLastRequestKind) return "unknown request kind " + std::to_string(r.kind());
  const auto kind = static_cast<RequestKind>(r.kind());
  if (needs_user(kind) && r.user().size() == 0) return "the request names no user";
  switch (kind) {
    case RequestKind::Play:
      return malformed_play(r);
    case RequestKind::Priority:
      if (!std::isfinite(r.factor())) return "priority factor is not a number";
      return std::nullopt;
    case RequestKind::Service:
      return malformed_service(r, cfg);
    default:
      return std::nullopt;
  }
}

wire::UserReply handle_request(core::Manager& manager, const wire::UserRequest& request, core::TimeUs now) {
  wire::UserReply reply = reply_to(request);
  if (const auto why = malformed(request, manager.config())) {
    reject(reply, core::RejectReason::Malformed, *why);
    return reply;
  }
  dispatch(manager, request, now, reply);
  return reply;
}

std::optional<wire::UserReply> not_permitted(const wire::UserRequest& request, Role role) {
  if (request.kind() > kLastRequestKind) return std::nullopt;
  const auto kind = static_cast<RequestKind>(request.kind());
  if (allowed(role, kind)) return std::nullopt;
  wire::UserReply reply = reply_to(request);
  reject(reply, core::RejectReason::NotPermitted,
         std::string("a ") + to_string(role) + " may not ask for " + to_string(kind) +
             " (a kiosk: play, stop and hints; an operator also cancel, priority, service and audit)");
  return reply;
}

wire::UserReply handle_hint(core::Manager& manager, const wire::Hint& hint, core::TimeUs now) {
  wire::UserReply reply = reply_to(hint);
  for (auto why : {name_past_bound("client", hint.client().size()), name_past_bound("user", hint.user().size())}) {
    if (!why) continue;
    reject(reply, core::RejectReason::Malformed, "hint refused: " + *why);
    return reply;
  }
  if (hint.disc() < 0 || hint.post() < 0) {
    reject(reply, core::RejectReason::Malformed,
           "hint refused: disc " + std::to_string(hint.disc()) + ", post " + std::to_string(hint.post()) +
               ": not a disc and post number");
    return reply;
  }
  fill(reply, manager.hint(core::Hint{hint.user().to_string(), hint.post(), hint.disc(), hint.time_us()}, now));
  return reply;
}

}  // namespace mhm::manager_dds
