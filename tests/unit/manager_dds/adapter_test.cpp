// The DDS adapter without DDS: ManagerService driven by hand with a fake
// WireSink. Every request gets one reply; a malformed sample is answered
// Malformed and never reaches the core; a request sent again is answered as
// before and served once, across a restart too; agents enter service only
// once ready; final statuses are forgotten after a while.

#include <algorithm>
#include <chrono>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include "mhm/manager_dds/manager_service.hpp"
#include "mhm/manager_dds/request_handler.hpp"
#include "mhm/manager_dds/store_bridge.hpp"
#include "mhm/manager_dds/protocol.hpp"
#include "mhm/manager_dds/snapshot.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/convert.hpp"
#include "mhm/wire/partitions.hpp"
#include "temp_dir.hpp"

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

// Each a request of its own (a sequence number of its own): the same one
// twice is a repeat (ReplyBook).
wire::UserRequest request(RequestKind kind, const std::string& user, int post, int disc) {
  static std::uint64_t next_seq = 1000;
  wire::UserRequest r;
  r.client("test");
  r.seq(next_seq++);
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
  static constexpr Participant kSelf{200};
  static ServiceOptions options() {
    ServiceOptions o;
    o.forget_after_us = 1'000'000;
    o.self = kSelf;
    return o;
  }
  // The reply to one request handled at `t_`.
  wire::UserReply ask(const wire::UserRequest& r, Role role = Role::Operator) {
    const std::size_t before = sink_.replies.size();
    service_.handle(RoleRequest{r, role}, t_);
    EXPECT_EQ(sink_.replies.size(), before + 1) << "one reply per request";
    return sink_.replies.back();
  }
  // Agent i of the plant is participant i + 1.
  Participant participant_of(core::AgentId a) const {
    const auto agents = all_agents(service_.manager().config());
    return Participant{static_cast<std::uint8_t>(std::find(agents.begin(), agents.end(), a) - agents.begin() + 1)};
  }
  // A status of `a` that says every link of it is matched.
  StatusHeard heard(core::AgentId a, const wire::AgentStatus& s) const {
    const core::PlantConfig& cfg = service_.manager().config();
    MatchedBy matched;
    for (const auto peer : all_agents(cfg)) matched[participant_of(peer)] = wire::Matched{0, 1, 1};
    matched[kSelf] = wire::Matched{static_cast<std::uint16_t>(wire::command_partitions(a, cfg).size()), 1};
    return StatusHeard{participant_of(a), a, matched, s};
  }
  // Every link matched on both sides.
  void every_agent_seen() {
    const core::PlantConfig& cfg = service_.manager().config();
    for (const auto a : all_agents(cfg)) {
      service_.handle(ReportWriterMatch{participant_of(a), true}, t_);
      for (const auto& w : wire::command_partitions(a, cfg)) {
        core::AgentId partition;
        EXPECT_TRUE(core::parse_agent(w, partition));
        service_.handle(CommandReaderMatch{participant_of(a), partition, true}, t_);
      }
    }
    const auto initial = core::PlantState::initial(cfg);
    for (const auto a : all_agents(cfg)) service_.handle(heard(a, wire::status_of(a, initial, {})), t_);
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

// A name at the wire's bound may be a longer one the deserializer cut: two
// users must never become one, so it is refused, and one character less is
// accepted.
TEST_F(AdapterTest, ANameAtTheWiresBoundIsRefusedNeverMerged) {
  const std::string at_bound(64, 'u');
  const auto long_user = ask(request(RequestKind::Play, at_bound, 1, 2));
  EXPECT_FALSE(long_user.ok());
  EXPECT_EQ(long_user.code(), static_cast<std::uint8_t>(core::RejectReason::Malformed));
  EXPECT_NE(long_user.reason().to_string().find("user name"), std::string::npos) << long_user.reason().to_string();
  auto long_client = request(RequestKind::Play, "ann", 1, 2);
  long_client.client(std::string(64, 'c'));
  const auto reply = ask(long_client);
  EXPECT_FALSE(reply.ok());
  EXPECT_NE(reply.reason().to_string().find("client name"), std::string::npos) << reply.reason().to_string();
  EXPECT_TRUE(service_.manager().requests().empty()) << "nothing reached the core";
  every_agent_seen();
  EXPECT_TRUE(ask(request(RequestKind::Play, std::string(63, 'u'), 1, 2)).ok()) << "63 characters fit";
}

// What the generated type support (fastddsgen 2.3, Fast CDR 1.0) does with
// a UserRequest from a writer whose strings are unbounded: it reads each
// string whole (Fast CDR checks no bound), then assigns its c_str() to the
// fixed_string<64>, which keeps the first 64 characters, and stops at a NUL.
// The fields after a cut string are read right. A name so cut is at the
// bound, and the manager refuses it.
wire::UserRequest from_foreign_writer(const std::string& client, const std::string& user) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(1024);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.max_size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  payload.encapsulation = cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
  cdr.serialize_encapsulation();
  // mhm.idl's UserRequest, member by member, every string unbounded.
  cdr << client << std::uint64_t{7} << std::uint8_t{0} << user << std::int32_t{3} << std::int32_t{11}
      << std::uint64_t{0} << 1.0 << std::string("player/4") << true;
  payload.length = static_cast<std::uint32_t>(cdr.getSerializedDataLength());
  wire::UserRequestPubSubType type;
  wire::UserRequest r;
  EXPECT_TRUE(type.deserialize(&payload, &r)) << "read, not refused";
  return r;
}

TEST(ForeignWriter, ANameLongerThanItsBoundIsCutToItThenRefused) {
  const core::PlantConfig cfg;
  const std::string shared(64, 'n');
  const wire::UserRequest a = from_foreign_writer("kiosk-1", shared + std::string(36, 'a'));
  const wire::UserRequest b = from_foreign_writer("kiosk-1", shared + std::string(36, 'b'));
  EXPECT_EQ(a.user().to_string(), shared) << "cut without a word to its first 64 characters";
  EXPECT_EQ(a.user(), b.user()) << "two users would be one";
  EXPECT_EQ(a.seq(), 7u);
  EXPECT_EQ(a.post(), 3);
  EXPECT_EQ(a.disc(), 11);
  EXPECT_EQ(a.agent().to_string(), "player/4");
  const auto why = malformed(a, cfg);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("the user name has 64 characters or more"), std::string::npos) << *why;

  const wire::UserRequest long_client = from_foreign_writer(std::string(100, 'c'), "ann");
  EXPECT_EQ(long_client.client().size(), 64u);
  ASSERT_TRUE(malformed(long_client, cfg));
  EXPECT_NE(malformed(long_client, cfg)->find("the client name"), std::string::npos);

  // A NUL (which an IDL string never holds) ends the name where it stands:
  // only a writer that means to can send it, and it could as well send the
  // shorter name itself (a user name is a claim, not a proof).
  const wire::UserRequest nul = from_foreign_writer("kiosk-1", std::string("ann\0bob", 7));
  EXPECT_EQ(nul.user().to_string(), "ann");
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

// The facts of one agent's readiness reach the core in the order handled:
// a match lost takes it out, found again brings it back.
TEST_F(AdapterTest, ReadinessFactsReachTheCoreInOrder) {
  every_agent_seen();
  const auto gripper = core::linear_element(0);
  const Participant p = participant_of(gripper);
  ASSERT_TRUE(service_.manager().agent_in_service(gripper));
  service_.handle(ReportWriterMatch{p, false}, t_);
  EXPECT_FALSE(service_.manager().agent_in_service(gripper));
  service_.handle(ReportWriterMatch{p, true}, t_);
  EXPECT_TRUE(service_.manager().agent_in_service(gripper));
  service_.handle(StatusLost{p}, t_);
  EXPECT_FALSE(service_.manager().agent_in_service(gripper)) << "an orderly stop is gone at once";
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
  service_.handle(heard(a->agent, wire::status_of(a->agent, initial, busy)), t_);
  service_.handle(wire::to_wire(*a, core::ActionReport{a->id, a->agent, true, ""}), t_);
  const std::string behind = core::to_string(a->agent) + ": not compared";
  auto audit = request(RequestKind::Audit, "", -1, -1);
  EXPECT_NE(ask(audit).text().to_string().find(behind), std::string::npos)
      << "its status still shows the action in flight";
  service_.handle(heard(a->agent, wire::status_of(a->agent, initial, wire::AgentActivity{})),
                  t_);  // the status after the report
  audit.seq(2);
  EXPECT_EQ(ask(audit).text().to_string().find(behind), std::string::npos);
}

// A client that heard no answer sends the same request again (the manager
// restarted, or the reply was lost): the same answer, one request served.
TEST_F(AdapterTest, ARequestSentAgainIsAnsweredAsBeforeAndServedOnce) {
  every_agent_seen();
  const auto play = request(RequestKind::Play, "ann", 1, 2);
  const auto first = ask(play);
  ASSERT_TRUE(first.ok()) << first.reason().to_string();
  const std::size_t commands = sink_.commands.size();
  const auto again = ask(play);
  EXPECT_TRUE(again.ok()) << "not refused as a second play of a user already served: " << again.reason().to_string();
  EXPECT_EQ(again.request_id(), first.request_id());
  EXPECT_EQ(again.seq(), play.seq());
  EXPECT_EQ(service_.manager().requests().size(), 1u);
  EXPECT_EQ(sink_.commands.size(), commands) << "nothing sent for the repeat";
  // A stop sent twice stops once; the second is not "not listening".
  const auto stop = request(RequestKind::Stop, "ann", -1, -1);
  const auto stopped = ask(stop);
  ASSERT_TRUE(stopped.ok()) << stopped.reason().to_string();
  EXPECT_TRUE(ask(stop).ok());
  // Another client's request with the same number is its own.
  auto other = request(RequestKind::Play, "bob", 3, 7);
  other.client("another");
  other.seq(play.seq());
  const auto bob = ask(other);
  ASSERT_TRUE(bob.ok()) << bob.reason().to_string();
  EXPECT_NE(bob.request_id(), first.request_id());
}

// With a store the answers are kept with their effect: a manager restarted
// on it answers a repeat as its predecessor did.
TEST(AdapterStore, ARepeatAfterARestartIsAnsweredAsBefore) {
  testing::TempDir dir;
  const core::PlantConfig cfg;
  const std::string db = dir.file("mhm.db");
  auto play = request(RequestKind::Play, "ann", 1, 2);
  wire::UserReply first;
  {
    auto opened = open_store(db, cfg);
    ASSERT_TRUE(std::holds_alternative<StoreStart>(opened));
    FakeSink sink;
    ServiceOptions o;
    o.agents_start_unknown = false;  // every agent in service: the play is accepted at once
    ManagerService service(cfg, sink, o, std::move(std::get<StoreStart>(opened)));
    service.handle(RoleRequest{play, Role::Kiosk}, wall_now());
    ASSERT_EQ(sink.replies.size(), 1u);
    first = sink.replies.back();
    ASSERT_TRUE(first.ok()) << first.reason().to_string();
  }  // killed: its reply may never have left
  auto opened = open_store(db, cfg);
  ASSERT_TRUE(std::holds_alternative<StoreStart>(opened));
  ASSERT_TRUE(std::get<StoreStart>(opened).stored);
  FakeSink sink;
  ServiceOptions o;
  o.agents_start_unknown = false;
  ManagerService service(cfg, sink, o, std::move(std::get<StoreStart>(opened)));
  service.restart(wall_now());
  service.handle(RoleRequest{play, Role::Kiosk}, wall_now());
  ASSERT_EQ(sink.replies.size(), 1u);
  EXPECT_TRUE(sink.replies.back().ok()) << sink.replies.back().reason().to_string();
  EXPECT_EQ(sink.replies.back().request_id(), first.request_id());
  EXPECT_EQ(service.manager().requests().size(), 1u) << "carried over, not served again";
}

TEST(ReplyBook, KeepsTheLatestAnswersByClientAndSequence) {
  ReplyBook book(2);
  const auto reply = [](const std::string& client, std::uint64_t seq, std::uint64_t id) {
    wire::UserReply r;
    r.client(client);
    r.seq(seq);
    r.ok(true);
    r.request_id(id);
    return r;
  };
  book.add(reply("a", 1, 10));
  book.add(reply("b", 1, 11));
  ASSERT_NE(book.find("a", 1), nullptr);
  EXPECT_EQ(book.find("a", 1)->request_id(), 10u);
  EXPECT_EQ(book.find("b", 1)->request_id(), 11u);
  EXPECT_EQ(book.find("a", 2), nullptr);
  book.add(reply("a", 2, 12));
  EXPECT_EQ(book.find("a", 1), nullptr) << "the oldest goes first";
  EXPECT_EQ(book.size(), 2u);
  const auto back = from_given(to_given(reply("c", 7, 13)));
  EXPECT_EQ(back.client().to_string(), "c");
  EXPECT_EQ(back.seq(), 7u);
  EXPECT_EQ(back.request_id(), 13u);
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
  ASSERT_EQ(s.out_of_service_why().size(), s.out_of_service().size());
  for (const auto& why : s.out_of_service_why())
    EXPECT_EQ(why.to_string(), wire::kNotYetSeen) << "an agent never heard is not gone";
}

TEST_F(AdapterTest, SnapshotsShowGrippersPlayersTheQueueHeadAndWhyAnAgentIsOut) {
  every_agent_seen();
  const core::PlantConfig& cfg = service_.manager().config();
  auto out = request(RequestKind::Service, "", -1, -1);
  out.agent("switching_matrix");
  out.in_service(false);
  out.seq(10);
  ASSERT_TRUE(ask(out).ok());
  // Without the matrix no request can play: both wait.
  auto first = request(RequestKind::Play, "ann", 1, 1);
  first.seq(11);
  ASSERT_TRUE(ask(first).ok());
  t_ += 1'000'000;
  auto second = request(RequestKind::Play, "bob", 2, 6);
  second.seq(12);
  ASSERT_TRUE(ask(second).ok());
  advance(1'000'000);
  const auto& s = sink_.snapshots.back();
  ASSERT_EQ(s.out_of_service().size(), 1u);
  ASSERT_EQ(s.out_of_service_why().size(), 1u);
  EXPECT_EQ(s.out_of_service_why()[0].to_string(), "taken out for maintenance");
  EXPECT_EQ(s.gripper_level().size(), static_cast<std::size_t>(cfg.columns));
  EXPECT_EQ(s.player_mode().size(), static_cast<std::size_t>(cfg.players()));
  EXPECT_EQ(s.player_post().size(), static_cast<std::size_t>(cfg.players()));
  ASSERT_EQ(s.queue_head().size(), 2u) << "both wait: the matrix is out";
  EXPECT_EQ(s.queue_head()[0].user().to_string(), "ann") << "longest waiting first";
  EXPECT_EQ(s.queue_head()[1].user().to_string(), "bob");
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

// The role of a request is the partition it came in: a kiosk asks for a
// listener's play and stop, the rest is an operator's, whatever the bus lets
// a client write.
TEST_F(AdapterTest, AKioskMayPlayAndStopButNotServiceCancelPriorityOrAudit) {
  every_agent_seen();
  auto out = request(RequestKind::Service, "", -1, -1);
  out.agent("linear_element/1");
  out.in_service(false);
  const auto refused = ask(out, Role::Kiosk);
  EXPECT_FALSE(refused.ok());
  EXPECT_EQ(refused.code(), static_cast<std::uint8_t>(core::RejectReason::NotPermitted));
  EXPECT_NE(refused.reason().to_string().find("a kiosk may not ask for service"), std::string::npos)
      << refused.reason().to_string();
  auto audit = request(RequestKind::Audit, "", -1, -1);
  auto cancel = request(RequestKind::Cancel, "", -1, -1);
  cancel.request_id(1);
  auto priority = request(RequestKind::Priority, "ann", -1, -1);
  priority.factor(0.5);
  for (const auto& r : {audit, cancel, priority})
    EXPECT_EQ(ask(r, Role::Kiosk).code(), static_cast<std::uint8_t>(core::RejectReason::NotPermitted));
  EXPECT_TRUE(ask(request(RequestKind::Play, "ann", 1, 2), Role::Kiosk).ok());
  EXPECT_TRUE(ask(request(RequestKind::Stop, "ann", -1, -1), Role::Kiosk).ok());
  EXPECT_TRUE(ask(out, Role::Operator).ok()) << "an operator may";
}

TEST_F(AdapterTest, ARequestThatLeadsToACommandCountsInTheDispatchLatency) {
  every_agent_seen();
  const auto arrived = ManagerService::Clock::now() - std::chrono::milliseconds(5);
  service_.handle(RoleRequest{request(RequestKind::Play, "ann", 1, 2), Role::Kiosk}, t_, arrived);
  ASSERT_FALSE(sink_.commands.empty());
  ASSERT_EQ(service_.request_latency().samples(), 1u) << "one sample per request, not per command";
  EXPECT_GE(service_.request_latency().percentile(0.5), 5000) << "from its arrival, not from its handling";
  // A request that sends nothing (a rejection) is not a dispatch.
  service_.handle(RoleRequest{request(RequestKind::Play, "bob", 2, 99999), Role::Kiosk}, t_,
                  ManagerService::Clock::now());
  EXPECT_EQ(service_.request_latency().samples(), 1u);
  EXPECT_EQ(service_.report_latency().samples(), 0u);
  advance(1'000'000);
  ASSERT_FALSE(sink_.snapshots.empty());
  EXPECT_EQ(sink_.snapshots.back().request_to_command().samples(), 1u);
  EXPECT_GE(sink_.snapshots.back().request_to_command().p99_us(), 5000);
  EXPECT_EQ(sink_.snapshots.back().report_to_command().p50_us(), -1);
}

wire::Participant wire_participant(std::uint8_t n) {
  wire::Participant p;
  p.value[0] = n;
  return p;
}

// What an agent says it matched is read for the manager's own participant
// only (another manager, the one before a restart, or a forger does not
// count); who commands it is listed first, so peers never crowd it out.
TEST(AgentStatus, WhatTheAgentMatchedIsReadForTheManagersOwnParticipant) {
  wire::AgentActivity act;
  act.matched[wire_participant(7)] = wire::Matched{3, 1};
  for (std::uint8_t peer = 10; peer < 60; ++peer) act.matched[wire_participant(peer)] = wire::Matched{0, 1, 1};
  act.matched[wire_participant(100)] = wire::Matched{2, 1};  // after fifty peers in the map's order
  const auto status = wire::status_of(core::player(1), core::PlantState::initial(core::PlantConfig{}), act);
  EXPECT_EQ(wire::matched_of(status, wire_participant(7)), (wire::Matched{3, 1}));
  EXPECT_EQ(wire::matched_of(status, wire_participant(100)), (wire::Matched{2, 1})) << "peers do not crowd it out";
  EXPECT_EQ(wire::matched_of(status, wire_participant(11)), (wire::Matched{0, 1, 1})) << "a peer, listed after";
  EXPECT_EQ(status.matched().size(), wire::kMaxStatusMatched);
}

}  // namespace
}  // namespace mhm::manager_dds
