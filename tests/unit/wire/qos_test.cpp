// The QoS of DESIGN.md section 5, and resource limits consistent with the
// real numbers of the plant (Fast DDS refuses max_samples below
// max_instances * max_samples_per_instance, and drops the 11th key by default).
#include <gtest/gtest.h>

#include "mhm/wire/qos.hpp"

namespace mhm::wire {
namespace {

namespace dds = eprosima::fastdds::dds;

template <class Q>
void expect_consistent_limits(const Q& q, int instances) {
  const auto& rl = q.resource_limits();
  EXPECT_GE(rl.max_instances, instances);
  EXPECT_GT(rl.max_instances, 0);  // 0 would mean unlimited: memory unbounded
  EXPECT_GE(rl.max_samples, rl.max_instances * rl.max_samples_per_instance);
  EXPECT_LE(rl.allocated_samples, rl.max_samples);
}

TEST(Qos, AgentCountFollowsThePlant) {
  core::PlantConfig cfg;
  EXPECT_EQ(agent_count(cfg), 22);
  cfg.columns = 8;
  cfg.column.player_levels = {200, 201};
  EXPECT_EQ(agent_count(cfg), 8 + 16 + 2);
  EXPECT_EQ(limits_for(cfg).agents, 26);
}

TEST(Qos, StreamsAreReliableKeepAll) {
  for (const auto& w : {qos::stream_writer()}) {
    EXPECT_EQ(w.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.history().kind, dds::KEEP_ALL_HISTORY_QOS);
  }
  const auto r = qos::stream_reader();
  EXPECT_EQ(r.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.history().kind, dds::KEEP_ALL_HISTORY_QOS);
}

TEST(Qos, AgentStatusIsKeyedTransientLocalWithALease) {
  QosLimits l;
  l.agents = 26;
  l.liveliness_lease = std::chrono::milliseconds(1500);
  const auto w = qos::agent_status_writer(l);
  const auto r = qos::agent_status_reader(l);
  for (auto kind : {w.durability().kind, r.durability().kind}) EXPECT_EQ(kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.history().kind, dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 1);
  EXPECT_EQ(w.liveliness().kind, dds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(w.liveliness().lease_duration.seconds, 1);
  EXPECT_EQ(w.liveliness().lease_duration.nanosec, 500'000'000u);
  // Offered lease must not exceed the requested one, or they never match.
  EXPECT_LE(w.liveliness().lease_duration.to_ns(), r.liveliness().lease_duration.to_ns());
  EXPECT_LT(w.liveliness().announcement_period.to_ns(), w.liveliness().lease_duration.to_ns());
  expect_consistent_limits(w, 26);
  expect_consistent_limits(r, 26);
}

TEST(Qos, RequestStatusIsBoundedForRealNumbers) {
  QosLimits l;
  const auto w = qos::request_status_writer(l);
  const auto r = qos::request_status_reader(l);
  EXPECT_EQ(w.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_GE(w.history().depth, 2);  // an unregistration never displaces the final status
  expect_consistent_limits(w, l.requests);
  expect_consistent_limits(r, l.requests);
  expect_consistent_limits(qos::user_reply_writer(l), l.replies);
  expect_consistent_limits(qos::user_reply_reader(l), l.replies);
  expect_consistent_limits(qos::snapshot_writer(), 1);
}

}  // namespace
}  // namespace mhm::wire
