#pragma once
// Core <-> wire conversions (after Open-RMF's convert_*.cpp). Going to the
// wire cannot fail. Coming from the wire, every enum and id is checked
// against the plant: a malformed sample gives an error text naming the
// problem, never undefined behaviour.

#include <string>
#include <variant>

#include "mhm/core/config.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"
#include "mhm/wire/types.hpp"

namespace mhm::wire {

// A value read off the wire, or why it was refused.
template <class T>
using Checked = std::variant<T, std::string>;

template <class T>
const T* value(const Checked<T>& c) {
  return std::get_if<T>(&c);
}
template <class T>
std::string error(const Checked<T>& c) {
  const auto* e = std::get_if<std::string>(&c);
  return e ? *e : std::string{};
}

AgentRef to_wire(core::AgentId a);
Checked<core::AgentId> from_wire(const AgentRef& a, const core::PlantConfig& cfg);

PlaceRef to_wire(const core::Place& p);
Checked<core::Place> from_wire(const PlaceRef& p, const core::PlantConfig& cfg);

// The wire's bound on Command::causes. Going to the wire keeps the latest
// (highest) ids: an agent checks the physical precondition anyway, a cause
// left off only shortens its wait.
inline constexpr std::size_t kMaxCauses = 8;

Command to_wire(const core::Action& a);
Checked<core::Action> from_wire(const Command& c, const core::PlantConfig& cfg);

// A report echoes its command; reason is cut to the wire's 256 characters.
Report to_wire(const core::Action& a, const core::ActionReport& r);
struct ReceivedReport {
  core::Action action;        // the command it answers
  core::ActionReport report;  // id and agent taken from the command
};
Checked<ReceivedReport> from_wire(const Report& r, const core::PlantConfig& cfg);

RequestStatus to_wire(const core::RequestStatus& s);
Checked<core::RequestStatus> from_wire(const RequestStatus& s, const core::PlantConfig& cfg);

}  // namespace mhm::wire
