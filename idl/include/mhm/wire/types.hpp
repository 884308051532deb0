#pragma once
// The generated wire types (idl/mhm.idl, fastddsgen at build time) and the
// type support of each, for Node's typed helpers.

#include "mhm.h"
#include "mhmPubSubTypes.h"

namespace mhm::wire {

template <class T>
struct PubSubOf;
template <> struct PubSubOf<Command> { using type = CommandPubSubType; };
template <> struct PubSubOf<Report> { using type = ReportPubSubType; };
template <> struct PubSubOf<AgentStatus> { using type = AgentStatusPubSubType; };
template <> struct PubSubOf<UserRequest> { using type = UserRequestPubSubType; };
template <> struct PubSubOf<Hint> { using type = HintPubSubType; };
template <> struct PubSubOf<UserReply> { using type = UserReplyPubSubType; };
template <> struct PubSubOf<RequestStatus> { using type = RequestStatusPubSubType; };
template <> struct PubSubOf<PlantSnapshot> { using type = PlantSnapshotPubSubType; };

}  // namespace mhm::wire
