#pragma once
// The request/reply protocol between the manager and its clients: the
// numbering of UserRequest.kind (idl/mhm.idl) and the reply topic's QoS.

#include <cstdint>

#include "mhm/wire/qos.hpp"

namespace mhm::manager_dds {

enum class RequestKind : std::uint8_t { Play, Stop, Cancel, Priority, Service, Audit };
inline constexpr std::uint8_t kLastRequestKind = static_cast<std::uint8_t>(RequestKind::Audit);

// The reply topic, made transient-local on both ends (mhm_wire has it
// volatile): a client may see the manager's reply writer before the manager
// has matched the client's reader, and a volatile reply written in that gap
// would be lost; from the writer's history it is delivered on matching.
inline wire::qos::DataWriterQos reply_writer_qos(const wire::QosLimits& limits) {
  auto q = wire::qos::user_reply_writer(limits);
  q.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}
inline wire::qos::DataReaderQos reply_reader_qos(const wire::QosLimits& limits) {
  auto q = wire::qos::user_reply_reader(limits);
  q.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}

}  // namespace mhm::manager_dds
