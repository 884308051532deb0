#pragma once
// One wire UserRequest in, one core call, one UserReply out. Every request
// gets exactly one reply. A malformed sample (unknown kind, empty user,
// impossible ids or factor) is answered here with a Malformed rejection and
// never reaches the core.

#include <optional>
#include <string>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/manager_dds/protocol.hpp"

namespace mhm::manager_dds {

// Why `request` cannot be given to the core, or nullopt when it can.
std::optional<std::string> malformed(const wire::UserRequest& request, const core::PlantConfig& cfg);

wire::UserReply handle_request(core::Manager& manager, const wire::UserRequest& request, core::TimeUs now);
// The NotPermitted reply to a request whose kind `role` may not ask for
// (protocol.hpp), or nullopt when it may (an unknown kind is malformed()'s).
std::optional<wire::UserReply> not_permitted(const wire::UserRequest& request, Role role);
// A hint: the core admits it (or refuses it with the reason); the reply's
// text says what the manager does with it.
wire::UserReply handle_hint(core::Manager& manager, const wire::Hint& hint, core::TimeUs now);

}  // namespace mhm::manager_dds
