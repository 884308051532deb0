#include "mhm/wire/qos.hpp"

#include <algorithm>
#include <type_traits>

namespace mhm::wire {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

int agent_count(const core::PlantConfig& cfg) { return cfg.columns + cfg.players() + 2; }

QosLimits limits_for(const core::PlantConfig& cfg) {
  QosLimits l;
  l.agents = agent_count(cfg);
  return l;
}

namespace {

Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = ms.count();
  return Duration_t(static_cast<int32_t>(count / 1000), static_cast<uint32_t>((count % 1000) * 1'000'000));
}

// Keyed, keep-last `depth`: max_samples must cover every instance (else
// creation fails). Depth 2 on topics whose instances get unregistered, so the
// unregistration does not push the final sample out before it is delivered.
template <class Qos>
void keyed_last(Qos& q, int instances, int depth) {
  const int n = std::max(instances, 1);
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.resource_limits().max_instances = n;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = n * depth;
  q.resource_limits().allocated_samples = std::min(n * depth, 64);
}

// Data sharing (on by default in 2.9 for bounded types on one host) keeps
// segments in /dev/shm that a killed process leaves behind: off, so a crash
// leaves nothing, whatever the transport.
//
// A lost sample (a full socket buffer on a loaded host: the whole plant
// starts at once) is repaired at the writer's next heartbeat, 3 s by
// default in 2.9: a command, a report or a status then waits that long.
// 100 ms instead; a writer sends periodic heartbeats only while a reader
// has not acknowledged everything, so an idle plant pays nothing for it.
template <class Qos>
void reliable(Qos& q, dds::DurabilityQosPolicyKind durability) {
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = durability;
  q.data_sharing().off();
  if constexpr (std::is_same_v<Qos, dds::DataWriterQos>) {
    q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100'000'000);
  }
}

template <class Qos>
void keep_all(Qos& q) {
  q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  // Unkeyed: one instance; bounded so a reader that never takes cannot grow
  // the writer without limit (a write then blocks max_blocking_time, fails).
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples = 5000;
  q.resource_limits().max_samples_per_instance = 5000;
}

}  // namespace

namespace qos {

DataWriterQos stream_writer() {
  DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  reliable(q, dds::VOLATILE_DURABILITY_QOS);
  keep_all(q);
  return q;
}

DataReaderQos stream_reader() {
  DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  reliable(q, dds::VOLATILE_DURABILITY_QOS);
  keep_all(q);
  return q;
}

DataWriterQos agent_status_writer(const QosLimits& limits) {
  DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, limits.agents, 1);
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = to_duration(limits.liveliness_lease);
  // Asserted well within the lease so one lost announcement is not a death.
  q.liveliness().announcement_period = to_duration(limits.liveliness_lease / 3);
  return q;
}

DataReaderQos agent_status_reader(const QosLimits& limits) {
  DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, limits.agents, 1);
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = to_duration(limits.liveliness_lease);
  return q;
}

DataWriterQos request_status_writer(const QosLimits& limits) {
  DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, limits.requests, 2);
  return q;
}

DataReaderQos request_status_reader(const QosLimits& limits) {
  DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, limits.requests, 2);
  return q;
}

// Transient-local: a client may see the manager's reply writer before the
// manager has matched the client's reader, and a volatile reply written in
// that gap would be lost; from the writer's history it is delivered on
// matching (the manager unregisters each reply once written, so the history
// stays small).
DataWriterQos user_reply_writer(const QosLimits& limits) {
  DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, limits.replies, 2);
  return q;
}

DataReaderQos user_reply_reader(const QosLimits& limits) {
  DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, limits.replies, 2);
  return q;
}

DataWriterQos snapshot_writer() {
  DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, 1, 1);
  return q;
}

DataReaderQos snapshot_reader() {
  DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  reliable(q, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  keyed_last(q, 1, 1);
  return q;
}

}  // namespace qos
}  // namespace mhm::wire
