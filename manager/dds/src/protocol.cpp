#include "mhm/manager_dds/protocol.hpp"

namespace mhm::manager_dds {

const char* to_string(RequestKind k) {
  switch (k) {
    case RequestKind::Play:
      return "play";
    case RequestKind::Stop:
      return "stop";
    case RequestKind::Cancel:
      return "cancel";
    case RequestKind::Priority:
      return "priority";
    case RequestKind::Service:
      return "service";
    case RequestKind::Audit:
      return "audit";
  }
  return "?";
}

const char* to_string(Role r) { return r == Role::Kiosk ? "kiosk" : "operator"; }

std::optional<Role> parse_role(const std::string& text) {
  for (const Role r : kRoles)
    if (text == to_string(r)) return r;
  return std::nullopt;
}

std::vector<std::string> request_partition(Role r) { return {std::string("role/") + to_string(r)}; }

bool allowed(Role r, RequestKind k) {
  // A kiosk serves a listener at its post: what the listener may ask for
  // itself. Another user's priority, a cancel by number, the plant's
  // service and audit are the library staff's.
  if (r == Role::Operator) return true;
  return k == RequestKind::Play || k == RequestKind::Stop;
}

}  // namespace mhm::manager_dds
