#pragma once
// The QoS of DESIGN.md section 5, one writer/reader pair per kind of topic, so
// both ends of a topic always agree. idl/WIRE.md states them for clients
// built on another DDS.
//
// Keyed topics in Fast DDS 2.9 keep at most `max_instances` keys (default 10;
// the 11th write fails silently) and refuse to create an entity whose
// max_samples < max_instances * max_samples_per_instance. The limits below are
// set from the real numbers: agents from the plant config, requests from a
// bound the manager keeps by unregistering final requests (see QosLimits).

#include <chrono>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "mhm/core/config.hpp"

namespace mhm::wire {

struct QosLimits {
  // Lease of agent-status writers: a silent agent is declared dead after it.
  std::chrono::milliseconds liveliness_lease{1000};
  // Agent-status instances: one per agent of the plant.
  int agents{22};
  // Request-status instances registered at once. A writer's instances are
  // only freed by unregister_instance() (Fast DDS drops the instance once
  // every reader acknowledged the unregistration), so the manager keeps the
  // most recent final requests and unregisters older ones: memory stays
  // bounded and a late client still sees recent outcomes.
  int requests{4096};
  // User-reply instances (keyed by client and seq): the manager unregisters
  // each reply right after writing it.
  int replies{1024};
};

// The number of agents in a plant: a linear element per column, every
// player, one carousel, one switching matrix.
int agent_count(const core::PlantConfig& cfg);
QosLimits limits_for(const core::PlantConfig& cfg);

namespace qos {
using eprosima::fastdds::dds::DataReaderQos;
using eprosima::fastdds::dds::DataWriterQos;

// mhm/command, mhm/report, mhm/user_request: reliable, keep-all, volatile.
DataWriterQos stream_writer();
DataReaderQos stream_reader();
// mhm/agent_status: keyed by agent, reliable, transient-local, keep-last 1,
// AUTOMATIC liveliness with the configured lease.
DataWriterQos agent_status_writer(const QosLimits& limits);
DataReaderQos agent_status_reader(const QosLimits& limits);
// mhm/request_status: keyed by request, reliable, transient-local, keep-last
// (depth 2, so an unregistration never hides the final status).
DataWriterQos request_status_writer(const QosLimits& limits);
DataReaderQos request_status_reader(const QosLimits& limits);
// mhm/user_reply: keyed by (client, seq), reliable, transient-local (depth 2).
DataWriterQos user_reply_writer(const QosLimits& limits);
DataReaderQos user_reply_reader(const QosLimits& limits);
// mhm/plant_state: one instance, reliable, transient-local, keep-last 1.
DataWriterQos snapshot_writer();
DataReaderQos snapshot_reader();
}  // namespace qos

}  // namespace mhm::wire
