#pragma once
// The generated wire types (idl/mhm.idl, fastddsgen at build time) and the
// type support of each, for Node's typed helpers.

#include <string>

#include "mhm.h"
#include "mhmPubSubTypes.h"

namespace mhm::wire {

template <class T>
struct PubSubOf;
template <>
struct PubSubOf<Command> {
  using type = CommandPubSubType;
};
template <>
struct PubSubOf<Report> {
  using type = ReportPubSubType;
};
template <>
struct PubSubOf<AgentStatus> {
  using type = AgentStatusPubSubType;
};
template <>
struct PubSubOf<UserRequest> {
  using type = UserRequestPubSubType;
};
template <>
struct PubSubOf<Hint> {
  using type = HintPubSubType;
};
template <>
struct PubSubOf<UserReply> {
  using type = UserReplyPubSubType;
};
template <>
struct PubSubOf<RequestStatus> {
  using type = RequestStatusPubSubType;
};
template <>
struct PubSubOf<PlantSnapshot> {
  using type = PlantSnapshotPubSubType;
};

// PlantSnapshot.out_of_service_why of an agent the manager has not heard
// since it began, and of one heard but never yet in service (its links
// still matching): the plant is starting, nothing was lost.
inline constexpr const char* kNotYetSeen = "not yet seen";
inline constexpr const char* kNotYetInService = "seen, not yet in service: its links are matching";
inline bool starting(const std::string& out_of_service_why) {
  return out_of_service_why == kNotYetSeen || out_of_service_why == kNotYetInService;
}

}  // namespace mhm::wire
