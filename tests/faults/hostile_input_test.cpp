// Hostile input: malformed and out-of-range samples on every topic
// the manager reads, requests from unknown users, a flood from one user, a
// storm from many; each is rejected or shed with a clear status, and the
// manager keeps serving everyone else.

#include <iostream>
#include <thread>

#include "faults_support.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"

namespace mhm::testing {
namespace {

wire::UserReply answered(Plant& plant, const wire::UserRequest& r) {
  auto answer = plant.client().call(r, 5s);
  if (const auto* no = std::get_if<clients::NoAnswer>(&answer)) {
    ADD_FAILURE() << "no answer: " << no->what;
    return {};
  }
  return std::get<wire::UserReply>(answer);
}

RejectReason code_of(const wire::UserReply& r) { return static_cast<RejectReason>(r.code()); }

// The manager still serves: a play from a fresh user reaches its player.
void expect_still_serving(Plant& plant, const std::string& user, int post, int disc) {
  auto r = plant.play(user, post, disc);
  // A post freed by a stop is free once the withdrawn delivery has ended.
  for (int i = 0; i < 100 && std::holds_alternative<core::Rejection>(r) &&
                  std::get<core::Rejection>(r).code == RejectReason::PostBusy;
       ++i) {
    std::this_thread::sleep_for(200ms);
    r = plant.play(user, post, disc);
  }
  ASSERT_TRUE(std::holds_alternative<std::uint64_t>(r)) << std::get<core::Rejection>(r).reason;
  const auto s = plant.wait_for(std::get<std::uint64_t>(r), RequestState::Playing, 30s);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(static_cast<RequestState>(s->state()), RequestState::Playing) << s->reason().to_string();
  plant.stop(user);
}

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    plant_ = std::make_unique<Plant>(test_name());
    ASSERT_EQ(plant_->start(), "");
  }
  std::unique_ptr<Plant> plant_;
};

TEST_F(Hostile, MalformedAndOutOfRangeRequestsAreRejectedWithTheReason) {
  Plant& plant = *plant_;
  auto bad_kind = clients::stop_request("x");
  bad_kind.kind(99);
  auto no_user = clients::play_request("", 1, 1);
  auto nan_priority = clients::priority_request("x", std::nan(""));
  auto bad_agent = clients::service_request("gripper/77", false);
  struct Case {
    const char* what;
    wire::UserRequest request;
    RejectReason code;
  };
  const std::vector<Case> cases{
      {"unknown kind", bad_kind, RejectReason::Malformed},
      {"no user", no_user, RejectReason::Malformed},
      {"negative disc", clients::play_request("x", 1, -3), RejectReason::Malformed},
      {"negative post", clients::play_request("x", -1, 3), RejectReason::Malformed},
      {"disc past the end", clients::play_request("x", 1, 1'000'000), RejectReason::UnknownDisc},
      {"post past the end", clients::play_request("x", 5000, 3), RejectReason::UnknownPost},
      {"NaN priority", nan_priority, RejectReason::Malformed},
      {"huge priority", clients::priority_request("x", 1e300), RejectReason::BadPriority},
      {"unknown agent", bad_agent, RejectReason::Malformed},
      {"unknown request", clients::cancel_request(123456789), RejectReason::UnknownRequest},
      {"stop from an unknown user", clients::stop_request("nobody-knows-me"), RejectReason::NothingToStop},
  };
  for (const Case& c : cases) {
    const auto reply = answered(plant, c.request);
    EXPECT_FALSE(reply.ok()) << c.what;
    EXPECT_EQ(code_of(reply), c.code) << c.what << ": " << reply.reason().to_string();
    EXPECT_FALSE(reply.reason().to_string().empty()) << c.what;
  }
  // A user name the manager never saw is just a new user; a long one is answered too.
  const auto long_name = answered(plant, clients::play_request(std::string(200, 'z'), 2, 10));
  EXPECT_TRUE(long_name.ok() || !long_name.reason().to_string().empty());
  expect_still_serving(plant, "after-garbage", 4, 12);
}

TEST_F(Hostile, GarbageOnTheAgentTopicsIsIgnoredAndServingGoesOn) {
  Plant& plant = *plant_;
  wire::NodeOptions o;
  o.name = "vandal";
  o.domain = plant.domain();
  o.transport = wire::Transport::Udp;
  auto made = wire::Node::create(o);
  ASSERT_TRUE(std::holds_alternative<std::unique_ptr<wire::Node>>(made));
  auto node = std::get<std::unique_ptr<wire::Node>>(std::move(made));
  const auto limits = wire::limits_for(plant.config());
  // In the carousel's partition, which the manager and every linear element
  // hear, and in one of no agent.
  const wire::Node::Partitions forged{"carousel", "forged"};
  auto reports = node->writer<wire::Report>(wire::topics::kReport, wire::qos::stream_writer(), nullptr, forged);
  auto statuses = node->writer<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_writer(limits),
                                                  nullptr, forged);
  // Matched first: a volatile sample written before would simply be lost.
  const int hearers = 1 + plant.config().columns;  // the manager and every linear element
  const auto matched = [&](eprosima::fastdds::dds::DataWriter* w) {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count >= hearers;
  };
  ASSERT_TRUE(eventually([&] { return matched(reports.raw()) && matched(statuses.raw()); }, 10s));
  for (int i = 0; i < 200; ++i) {
    wire::Command c;
    c.action_id(1'000'000 + static_cast<std::uint64_t>(i));
    wire::AgentRef a;
    a.kind(static_cast<std::uint8_t>(i % 7));  // kinds 4..6 do not exist
    a.index(i % 2 ? 1'000'000 : -5);
    c.agent(a);
    c.kind(static_cast<std::uint8_t>(i % 13));  // ActionKind ends at 8
    c.level(-100000);
    wire::Report r;
    r.action(c);
    r.ok(i % 3 == 0);
    r.reason(std::string(200, 'x'));
    reports.write(r);
  }
  wire::AgentStatus bogus;
  bogus.kind(9);
  bogus.index(3);
  statuses.write(bogus);
  wire::AgentStatus wrong_size;
  wrong_size.kind(static_cast<std::uint8_t>(core::AgentKind::LinearElement));
  wrong_size.index(40);
  wrong_size.contents(std::vector<std::int32_t>(1024, 7));
  statuses.write(wrong_size);
  // The reports reached the manager (it hears every partition) and were
  // refused. The statuses of unknown agents never get that far: the status
  // reader holds one instance per agent of the plant, all taken, and drops
  // a sample of any new key.
  const std::string log = plant.processes().log_path("manager");
  const auto since = std::chrono::system_clock::time_point{};
  EXPECT_TRUE(eventually([&] { return logged_at(log, "ignored a malformed report", since).has_value(); }, 5s)) << log;
  expect_still_serving(plant, "after-vandal", 6, 21);
  auto audit = plant.mhmctl({"audit"});
  EXPECT_NE(audit.out.find("no differences"), std::string::npos) << audit.out;
}

TEST_F(Hostile, AFloodFromOneUserDisqualifiesItAndOthersAreServed) {
  Plant& plant = *plant_;
  int accepted = 0;
  int limited = 0;
  std::string why;
  for (int i = 0; i < 30; ++i) {
    const auto reply = answered(plant, clients::play_request("flooder", 7, 100 + i));
    if (reply.ok()) ++accepted;
    const auto code = code_of(reply);
    if (!reply.ok() && (code == RejectReason::TooManyRequests || code == RejectReason::UserDisqualified)) {
      ++limited;
      why = reply.reason().to_string();
    }
  }
  EXPECT_LE(accepted, 1);
  EXPECT_GT(limited, 0);
  std::cout << "[ figures  ] flood of 30 plays from one user: " << accepted << " accepted, " << limited
            << " refused by the limits, e.g. \"" << why << "\"\n";
  expect_still_serving(plant, "bystander", 8, 33);
}

TEST_F(Hostile, AStormFromManyUsersIsAnsweredAndShedAndServingGoesOn) {
  Plant& plant = *plant_;
  std::map<std::string, int> outcomes;
  int accepted = 0;
  const auto t0 = Clock::now();
  for (int u = 0; u < 120; ++u) {
    const auto reply = answered(plant, clients::play_request("storm" + std::to_string(u), u % 40, (u * 7) % 480));
    if (reply.ok())
      ++accepted;
    else
      EXPECT_FALSE(reply.reason().to_string().empty());
    ++outcomes[reply.ok() ? "accepted" : core::to_string(code_of(reply))];
  }
  const double storm_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GT(accepted, 0);
  std::cout << "[ figures  ] storm of 120 plays from 120 users in " << storm_s << " s:";
  for (const auto& [what, n] : outcomes) std::cout << " " << what << "=" << n;
  std::cout << "\n";
  // The storm's users leave; the next user is served.
  for (int u = 0; u < 120; ++u) plant.client().call(clients::stop_request("storm" + std::to_string(u)), 2s);
  expect_still_serving(plant, "calm", 2, 44);
}

}  // namespace
}  // namespace mhm::testing
