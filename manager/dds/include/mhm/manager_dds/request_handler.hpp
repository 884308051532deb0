#pragma once
// One wire UserRequest in, one core call, one UserReply out. Every request
// gets exactly one reply. A malformed sample (unknown kind, empty user,
// impossible ids or factor) is answered here with a Malformed rejection and
// never reaches the core.

#include <optional>
#include <string>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"

namespace mhm::manager_dds {

// The numbering of UserRequest.kind on the wire (idl/mhm.idl).
enum class RequestKind : std::uint8_t { Play, Stop, Cancel, Priority, Service, Audit };

// Why `request` cannot be given to the core, or nullopt when it can.
std::optional<std::string> malformed(const wire::UserRequest& request, const core::PlantConfig& cfg);

wire::UserReply handle_request(core::Manager& manager, const wire::UserRequest& request,
                               core::TimeUs now);

}  // namespace mhm::manager_dds
