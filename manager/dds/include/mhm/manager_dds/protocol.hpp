#pragma once
// The request/reply protocol between the manager and its clients: the
// numbering of UserRequest.kind (idl/mhm.idl, idl/WIRE.md), and the roles a
// request is sent in.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mhm/wire/qos.hpp"

namespace mhm::manager_dds {

enum class RequestKind : std::uint8_t { Play, Stop, Cancel, Priority, Service, Audit };
inline constexpr std::uint8_t kLastRequestKind = static_cast<std::uint8_t>(RequestKind::Audit);
const char* to_string(RequestKind k);

// Who a request comes from. A client writes its requests in the DDS
// partition of its role, and the manager reads each role's partition with a
// reader of its own, so it knows the role of every request. DDS Security's
// permissions (launch/make-pki.sh) let an identity write in its own role's
// partition only; without security the partition is the client's word. A
// request in no partition (a client that does not know roles) is a kiosk's.
//   kiosk:    play, stop (a listener at a post), and hints
//   operator: also cancel, priority, service and audit
enum class Role : std::uint8_t { Kiosk, Operator };
inline constexpr Role kRoles[] = {Role::Kiosk, Role::Operator};
const char* to_string(Role r);                            // "kiosk", "operator"
std::optional<Role> parse_role(const std::string& text);  // kiosk|operator
std::vector<std::string> request_partition(Role r);       // {"role/kiosk"}
bool allowed(Role r, RequestKind k);

}  // namespace mhm::manager_dds
