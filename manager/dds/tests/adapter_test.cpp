// The DDS adapter without DDS: ManagerService driven by hand with a fake
// WireSink. Every request gets one reply; a malformed sample is answered
// Malformed and never reaches the core; agents enter service only once
// ready; final statuses are forgotten after a while.

#include <chrono>

#include <gtest/gtest.h>

#include "mhm/manager_dds/manager_service.hpp"
#include "mhm/manager_dds/protocol.hpp"
#include "mhm/manager_dds/snapshot.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/convert.hpp"

namespace mhm::manager_dds {
namespace {

struct FakeSink : WireSink {
  void command(const wire::Command& c) override { commands.push_back(c); }
  void request_status(const wire::RequestStatus& s) override { statuses.push_back(s); }
  void forget_request(const wire::RequestStatus& s) override { forgotten.push_back(s.id()); }
  void reply(const wire::UserReply& r) override { replies.push_back(r); }
  void snapshot(const wire::PlantSnapshot& s) override { snapshots.push_back(s); }
  std::vector<wire::Command> commands;
  std::vector<wire::RequestStatus> statuses;
  std::vector<std::uint64_t> forgotten;
  std::vector<wire::UserReply> replies;
  std::vector<wire::PlantSnapshot> snapshots;
};

TimeUs wall_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

wire::UserRequest request(RequestKind kind, const std::string& user, int post, int disc) {
  wire::UserRequest r;
  r.client("test");
  r.seq(1);
  r.kind(static_cast<std::uint8_t>(kind));
  r.user(user);
  r.post(post);
  r.disc(disc);
  r.factor(1.0);
  return r;
}

class AdapterTest : public ::testing::Test {
 protected:
  AdapterTest() : service_(core::PlantConfig{}, sink_, options()) {}
  static ServiceOptions options() {
    ServiceOptions o;
    o.forget_after_us = 1'000'000;
    return o;
  }
  // The reply to one request handled at `t_`.
  wire::UserReply ask(const wire::UserRequest& r) {
    const std::size_t before = sink_.replies.size();
    service_.handle(r, t_);
    EXPECT_EQ(sink_.replies.size(), before + 1) << "one reply per request";
    return sink_.replies.back();
  }
  void every_agent_seen() {
    for (const auto a : all_agents(service_.manager().config())) service_.handle(AgentLiveliness{a, true}, t_);
  }
  void advance(TimeUs us) {
    t_ += us;
    service_.on_time(t_);
  }

  FakeSink sink_;
  TimeUs t_{wall_now()};
  ManagerService service_;
};

TEST_F(AdapterTest, MalformedSamplesAreAnsweredMalformedAndNeverReachTheCore) {
  auto unknown_kind = request(RequestKind::Play, "ann", 1, 2);
  unknown_kind.kind(42);
  const auto cases = {unknown_kind, request(RequestKind::Play, "", 1, 2), request(RequestKind::Play, "ann", 1, -5),
                      request(RequestKind::Play, "ann", -1, 2), request(RequestKind::Stop, "", -1, -1)};
  for (const auto& r : cases) {
    const auto reply = ask(r);
    EXPECT_FALSE(reply.ok());
    EXPECT_EQ(reply.code(), static_cast<std::uint8_t>(core::RejectReason::Malformed)) << reply.reason().to_string();
    EXPECT_EQ(reply.client().to_string(), "test");
  }
  auto priority = request(RequestKind::Priority, "ann", -1, -1);
  priority.factor(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(ask(priority).code(), static_cast<std::uint8_t>(core::RejectReason::Malformed));
  auto service = request(RequestKind::Service, "", -1, -1);
  service.agent("player/99");
  EXPECT_EQ(ask(service).code(), static_cast<std::uint8_t>(core::RejectReason::Malformed));
  EXPECT_TRUE(service_.manager().requests().empty()) << "nothing reached the core";
  EXPECT_TRUE(sink_.statuses.empty());
}

TEST_F(AdapterTest, AnIdPastThePlantIsTheCoresQuestion) {
  const auto reply = ask(request(RequestKind::Play, "ann", 1, 9999));
  EXPECT_FALSE(reply.ok());
  EXPECT_EQ(reply.code(), static_cast<std::uint8_t>(core::RejectReason::UnknownDisc));
}

TEST_F(AdapterTest, AgentsEnterServiceOnlyOnceReady) {
  const auto first = ask(request(RequestKind::Play, "ann", 1, 2));
  EXPECT_FALSE(first.ok()) << "no agent ready yet: disc 2's column has no gripper in service";
  every_agent_seen();
  const auto played = ask(request(RequestKind::Play, "ann", 1, 2));
  ASSERT_TRUE(played.ok()) << played.reason().to_string();
  EXPECT_GT(played.request_id(), 0u);
  EXPECT_FALSE(sink_.commands.empty()) << "the request's first commands went out";
  EXPECT_FALSE(sink_.statuses.empty());
}

// Readiness changes are posted from several threads: one overtaken by a
// later change (a higher sequence number) is dropped, not applied last.
TEST_F(AdapterTest, AnOvertakenReadinessChangeIsDropped) {
  every_agent_seen();
  const auto gripper = core::linear_element(0);
  service_.handle(AgentLiveliness{gripper, false, 7}, t_);
  service_.handle(AgentLiveliness{gripper, true, 6}, t_);  // computed before, arrived after
  EXPECT_FALSE(service_.manager().agent_in_service(gripper));
  service_.handle(AgentLiveliness{gripper, true, 8}, t_);
  EXPECT_TRUE(service_.manager().agent_in_service(gripper));
}

// An agent writes its report, then its status, on two topics: an audit
// between the two does not take the older status for the truth (it would
// "repair" the report away), and says it did not compare that agent.
TEST_F(AdapterTest, AnAuditDoesNotCompareAnAgentWhoseStatusIsOlderThanItsReport) {
  every_agent_seen();
  ASSERT_EQ(ask(request(RequestKind::Play, "ann", 1, 2)).ok(), true);
  ASSERT_FALSE(sink_.commands.empty());
  const auto action = wire::from_wire(sink_.commands.front(), service_.manager().config());
  const core::Action* a = wire::value(action);
  ASSERT_NE(a, nullptr);
  wire::AgentActivity busy;
  busy.current_action = a->id;
  const auto initial = core::PlantState::initial(service_.manager().config());
  service_.handle(wire::status_of(a->agent, initial, busy), t_);
  service_.handle(wire::to_wire(*a, core::ActionReport{a->id, a->agent, true, ""}), t_);
  const std::string behind = core::to_string(a->agent) + ": not compared";
  auto audit = request(RequestKind::Audit, "", -1, -1);
  EXPECT_NE(ask(audit).text().to_string().find(behind), std::string::npos) << "its status still shows the action in flight";
  service_.handle(wire::status_of(a->agent, initial, wire::AgentActivity{}), t_);  // the status after the report
  audit.seq(2);
  EXPECT_EQ(ask(audit).text().to_string().find(behind), std::string::npos);
}

TEST_F(AdapterTest, FinalStatusesAreForgottenAfterAWhile) {
  every_agent_seen();
  const auto played = ask(request(RequestKind::Play, "ann", 1, 2));
  ASSERT_TRUE(played.ok());
  auto cancel = request(RequestKind::Cancel, "", -1, -1);
  cancel.request_id(played.request_id());
  ASSERT_TRUE(ask(cancel).ok());
  advance(10'000);
  EXPECT_TRUE(sink_.forgotten.empty());
  advance(options().forget_after_us);
  ASSERT_EQ(sink_.forgotten.size(), 1u);
  EXPECT_EQ(sink_.forgotten.front(), played.request_id());
}

TEST_F(AdapterTest, SnapshotsCarryThePlantsSizeAndWhoIsOutOfService) {
  advance(0);
  ASSERT_FALSE(sink_.snapshots.empty());
  const auto& s = sink_.snapshots.back();
  EXPECT_EQ(s.disc_place().size(), static_cast<std::size_t>(core::PlantConfig{}.discs));
  EXPECT_EQ(s.posts(), core::PlantConfig{}.posts) << "a client without the plant file learns the posts here";
  EXPECT_EQ(s.out_of_service().size(), all_agents(core::PlantConfig{}).size()) << "none seen yet";
}

}  // namespace
}  // namespace mhm::manager_dds

namespace mhm::manager_dds {
namespace {

TEST(LatencyWindow, NearestRankPercentilesOverTheLatestSamples) {
  LatencyWindow w(100);
  EXPECT_EQ(w.percentile(0.5), -1) << "no sample yet";
  for (int i = 1; i <= 100; ++i) w.add(i);
  EXPECT_EQ(w.percentile(0.5), 50);
  EXPECT_EQ(w.percentile(0.99), 99);
  EXPECT_EQ(w.percentile(1.0), 100);
  EXPECT_EQ(w.percentile(0.0), 1);
  for (int i = 0; i < 100; ++i) w.add(1000);  // the window moves on: old samples are gone
  EXPECT_EQ(w.percentile(0.01), 1000);
  EXPECT_EQ(w.samples(), 200u);
}

TEST_F(AdapterTest, ARequestThatLeadsToACommandCountsInTheDispatchLatency) {
  every_agent_seen();
  const auto arrived = ManagerService::Clock::now() - std::chrono::milliseconds(5);
  service_.handle(request(RequestKind::Play, "ann", 1, 2), t_, arrived);
  ASSERT_FALSE(sink_.commands.empty());
  ASSERT_EQ(service_.request_latency().samples(), 1u) << "one sample per request, not per command";
  EXPECT_GE(service_.request_latency().percentile(0.5), 5000) << "from its arrival, not from its handling";
  // A request that sends nothing (a rejection) is not a dispatch.
  service_.handle(request(RequestKind::Play, "bob", 2, 99999), t_, ManagerService::Clock::now());
  EXPECT_EQ(service_.request_latency().samples(), 1u);
  EXPECT_EQ(service_.report_latency().samples(), 0u);
  advance(1'000'000);
  ASSERT_FALSE(sink_.snapshots.empty());
  EXPECT_EQ(sink_.snapshots.back().request_to_command().samples(), 1u);
  EXPECT_GE(sink_.snapshots.back().request_to_command().p99_us(), 5000);
  EXPECT_EQ(sink_.snapshots.back().report_to_command().p50_us(), -1);
}

}  // namespace
}  // namespace mhm::manager_dds

#include "mhm/manager_dds/manager_node.hpp"
#include "mhm/wire/partitions.hpp"

namespace mhm::manager_dds {
namespace {
using namespace std::chrono_literals;

AgentDirectory::Participant participant(std::uint8_t n) {
  AgentDirectory::Participant p;
  p.value[0] = n;
  return p;
}

bool became(const std::vector<AgentLiveliness>& changes, core::AgentId a, bool ready) {
  return std::any_of(changes.begin(), changes.end(),
                     [&](const AgentLiveliness& l) { return l.agent == a && l.alive == ready; });
}

const auto kManager = participant(100);

// The manager's side of agent `a`'s links, as participant `p`: its report
// writer and its command reader in each partition it reads.
void matched_by_manager(AgentDirectory& d, const core::PlantConfig& cfg, const AgentDirectory::Participant& p,
                        core::AgentId a) {
  (void)d.report_writer(p, true);
  for (const auto& w : wire::command_partitions(a, cfg)) {
    core::AgentId partition;
    EXPECT_TRUE(core::parse_agent(w, partition));
    (void)d.command_reader(p, partition, true);
  }
}
constexpr wire::Matched kHearsOne{1, 1};  // the agent matched one command writer and the report reader
constexpr std::chrono::milliseconds kLease{1000};
const AgentDirectory::Clock::time_point kT0{};

TEST(AgentDirectory, AnAgentIsReadyOnlyOnceItHearsEveryPartitionItReadsCommandsIn) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto le = core::linear_element(2);
  const auto p = participant(1);
  EXPECT_TRUE(d.saw_status(p, le, wire::Matched{2, 1}, kT0).empty());
  EXPECT_TRUE(d.report_writer(p, true).empty());
  EXPECT_TRUE(d.command_reader(p, le, true).empty()) << "not yet: the carousel's rotations are not heard";
  EXPECT_TRUE(became(d.command_reader(p, core::carousel(), true), le, true));
  EXPECT_TRUE(became(d.command_reader(p, core::carousel(), false), le, false));

  const auto player = core::player(4);
  const auto q = participant(2);
  (void)d.saw_status(q, player, kHearsOne, kT0);
  (void)d.report_writer(q, true);
  EXPECT_TRUE(became(d.command_reader(q, player, true), player, true)) << "a player hears its own commands only";
  // Another partition's match is not its own.
  const auto r = participant(3);
  (void)d.saw_status(r, core::player(5), kHearsOne, kT0);
  (void)d.report_writer(r, true);
  EXPECT_TRUE(d.command_reader(r, player, true).empty());
}

// Matched on the manager's side only, a volatile reader may still drop
// what it is sent: the agent's own status must say it hears the manager.
TEST(AgentDirectory, AnAgentIsReadyOnlyOnceItsOwnSideHasMatchedTheManager) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto le = core::linear_element(0);
  const auto p = participant(1);
  (void)d.report_writer(p, true);
  (void)d.command_reader(p, le, true);
  (void)d.command_reader(p, core::carousel(), true);
  EXPECT_TRUE(d.saw_status(p, le, wire::Matched{}, kT0).empty()) << "its reader has matched nothing of ours yet";
  EXPECT_TRUE(d.saw_status(p, le, wire::Matched{1, 1}, kT0).empty()) << "one of the two command writers";
  EXPECT_TRUE(d.saw_status(p, le, wire::Matched{2, 0}, kT0).empty()) << "its reports would not reach us";
  EXPECT_TRUE(became(d.saw_status(p, le, wire::Matched{2, 1}, kT0), le, true));
  EXPECT_TRUE(became(d.saw_status(p, le, wire::Matched{1, 1}, kT0), le, false)) << "it lost one of ours";
}

// Alive while its statuses come: a pause longer than the lease is a death,
// and the next status (same participant, same matches) a return.
TEST(AgentDirectory, AnAgentWhoseStatusesStopIsGoneAfterTheLeaseAndBackWithTheNextOne) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto player = core::player(3);
  const auto p = participant(1);
  (void)d.report_writer(p, true);
  (void)d.command_reader(p, player, true);
  EXPECT_TRUE(became(d.saw_status(p, player, kHearsOne, kT0), player, true));
  EXPECT_TRUE(d.expire(kT0 + kLease).empty()) << "a status a lease old still counts";
  EXPECT_TRUE(d.saw_status(p, player, kHearsOne, kT0 + 900ms).empty()) << "renewed";
  EXPECT_TRUE(d.expire(kT0 + 1800ms).empty());
  EXPECT_TRUE(became(d.expire(kT0 + 1901ms), player, false));
  EXPECT_TRUE(d.expire(kT0 + 5s).empty()) << "told once";
  EXPECT_TRUE(became(d.saw_status(p, player, kHearsOne, kT0 + 6s), player, true))
      << "its matches were kept: back with its next status";
}

// A gripper restarting hands discs to its players and the carousel: it is
// ready only once each live one's reports and its own reach both ways (a
// player that missed its place report would refuse the load). Peers not
// alive are not waited for, and a ready agent is not taken out when a peer
// comes (the peer waits for the links itself).
TEST(AgentDirectory, AnAgentRestartingIsReadyOnlyOnceItsReportsAndItsLivePeersReachBothWays) {
  core::PlantConfig cfg;
  AgentDirectory d{cfg, kManager, kLease};
  const auto player = core::player(6);  // column 2's first
  const auto gripper = core::linear_element(2);
  const auto pp = participant(1);
  const auto pg = participant(2);
  const auto bring_up = [&](const auto& p, core::AgentId a, wire::MatchedBy m) {
    matched_by_manager(d, cfg, p, a);
    m[kManager] = wire::Matched{static_cast<std::uint16_t>(wire::command_partitions(a, cfg).size()), 1, 0};
    return d.saw_status(p, a, m, kT0);
  };
  EXPECT_TRUE(became(bring_up(participant(3), core::switching_matrix(), {}), core::switching_matrix(), true))
      << "it has no peers";
  EXPECT_TRUE(became(bring_up(pp, player, {}), player, true)) << "no live peer to wait for";
  EXPECT_TRUE(bring_up(pg, gripper, {}).empty()) << "the player is alive: their reports must reach";
  // The player's ends of both links are matched...
  EXPECT_TRUE(d.saw_status(pp, player, wire::MatchedBy{{kManager, {1, 1, 0}}, {pg, {0, 1, 1}}}, kT0).empty())
      << "...not yet the gripper's";
  const auto ready = d.saw_status(pg, gripper, wire::MatchedBy{{kManager, {2, 1, 0}}, {pp, {0, 1, 1}}}, kT0);
  EXPECT_TRUE(became(ready, gripper, true));
  EXPECT_FALSE(became(ready, player, false)) << "the player stays ready";

  // Restarted at once as a new participant, the manager's side matched at
  // once: the links are checked again for it.
  const auto pg2 = participant(4);
  EXPECT_TRUE(became(bring_up(pg2, gripper, {}), gripper, false)) << "a new participant, its links not matched";
  (void)d.saw_status(pp, player, wire::MatchedBy{{kManager, {1, 1, 0}}, {pg2, {0, 1, 1}}}, kT0);
  EXPECT_TRUE(became(d.saw_status(pg2, gripper, wire::MatchedBy{{kManager, {2, 1, 0}}, {pp, {0, 1, 1}}}, kT0),
                     gripper, true));
}

// Column 2's first player and its gripper, each its own participant, with
// the manager's side of their links matched; their statuses are the test's.
struct ColumnTwo {
  core::PlantConfig cfg;
  AgentDirectory d{cfg, kManager, kLease};
  const core::AgentId player = core::player(6);
  const core::AgentId gripper = core::linear_element(2);
  const AgentDirectory::Participant pp = participant(1);
  const AgentDirectory::Participant pg = participant(2);
  ColumnTwo() {
    matched_by_manager(d, cfg, pp, player);
    matched_by_manager(d, cfg, pg, gripper);
  }
};

// Back from out of service as the same participant (its statuses lapsed),
// an agent is checked again: a peer may have dropped it meanwhile.
TEST(AgentDirectory, AnAgentBackFromOutOfServiceHasItsPeerLinksCheckedAgain) {
  ColumnTwo c;
  (void)c.d.saw_status(c.pp, c.player, wire::MatchedBy{{kManager, {1, 1, 0}}, {c.pg, {0, 1, 1}}}, kT0);
  const wire::MatchedBy linked{{kManager, {2, 1, 0}}, {c.pp, {0, 1, 1}}};
  EXPECT_TRUE(became(c.d.saw_status(c.pg, c.gripper, linked, kT0), c.gripper, true));
  EXPECT_TRUE(became(c.d.expire(kT0 + 1001ms), c.gripper, false)) << "its statuses lapsed";
  // Meanwhile the player lost the gripper's participant.
  (void)c.d.saw_status(c.pp, c.player, wire::MatchedBy{{kManager, {1, 1, 0}}}, kT0 + 1100ms);
  EXPECT_TRUE(c.d.saw_status(c.pg, c.gripper, linked, kT0 + 1200ms).empty())
      << "not back while the player cannot hear it";
  EXPECT_TRUE(became(
      c.d.saw_status(c.pp, c.player, wire::MatchedBy{{kManager, {1, 1, 0}}, {c.pg, {0, 1, 1}}}, kT0 + 1300ms),
      c.gripper, true));
}

// An agent kept out of service by a link that never comes says which, once
// it has waited a while (a normal start is not reported), and again only
// that much later.
TEST(AgentDirectory, AnAgentLongOutOfServiceSaysWhichLinkItLacks) {
  ColumnTwo c;
  (void)c.d.saw_status(c.pp, c.player, wire::MatchedBy{{kManager, {1, 1, 0}}}, kT0);
  (void)c.d.saw_status(c.pg, c.gripper, wire::MatchedBy{{kManager, {2, 1, 0}}, {c.pp, {0, 1, 1}}}, kT0);
  EXPECT_TRUE(c.d.overdue(kT0, 5s).empty());
  EXPECT_TRUE(c.d.overdue(kT0 + 4s, 5s).empty()) << "a start takes a while";
  // The player came first (no live peer to wait for) and is in service;
  // its status does not list the gripper yet.
  const auto told = c.d.overdue(kT0 + 5s, 5s);
  ASSERT_EQ(told.size(), 1u);
  EXPECT_EQ(told[0],
            "linear_element/2 is alive but not in service: the reports of player/6 do not reach it: the writer's end is "
            "not matched yet");
  EXPECT_TRUE(c.d.overdue(kT0 + 6s, 5s).empty()) << "not again at once";
  EXPECT_EQ(c.d.overdue(kT0 + 10s, 5s).size(), 1u);
}

// What an agent says it matched is read for the manager's own participant
// only (another manager, the one before a restart, or a forger does not
// count); who commands it is listed first, so peers never crowd it out.
TEST(AgentDirectory, WhatTheAgentMatchedIsReadForTheManagersOwnParticipant) {
  wire::AgentActivity act;
  act.matched[participant(7)] = wire::Matched{3, 1};
  for (std::uint8_t peer = 10; peer < 60; ++peer) act.matched[participant(peer)] = wire::Matched{0, 1, 1};
  act.matched[kManager] = wire::Matched{2, 1};  // after fifty peers in the map's order
  const auto status = wire::status_of(core::player(1), core::PlantState::initial(core::PlantConfig{}), act);
  EXPECT_EQ(wire::matched_of(status, participant(7)), (wire::Matched{3, 1}));
  EXPECT_EQ(wire::matched_of(status, kManager), (wire::Matched{2, 1})) << "peers do not crowd it out";
  EXPECT_EQ(wire::matched_of(status, participant(11)), (wire::Matched{0, 1, 1})) << "a peer, listed after";
  EXPECT_EQ(status.matched().size(), wire::kMaxStatusMatched);
}

}  // namespace
}  // namespace mhm::manager_dds
