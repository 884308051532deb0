// Hostile input: malformed and out-of-range samples on every topic
// the manager reads, requests from unknown users, a flood from one user, a
// storm from many, a command recorded from the bus and written again, names
// longer than the wire's bound from a client whose strings are unbounded;
// each is rejected, shed or ignored with a clear status, and the plant
// keeps serving everyone else.

#include <algorithm>
#include <iostream>
#include <map>
#include <sstream>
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

// A participant of the test's own on the plant's domain.
std::unique_ptr<wire::Node> join(Plant& plant, const std::string& name) {
  wire::NodeOptions o;
  o.name = name;
  o.domain = plant.domain();
  o.transport = wire::Transport::Udp;
  auto made = wire::Node::create(o);
  if (auto* err = std::get_if<wire::NodeError>(&made)) throw std::runtime_error(err->message);
  return std::get<std::unique_ptr<wire::Node>>(std::move(made));
}

bool writer_matched(eprosima::fastdds::dds::DataWriter* w, int at_least) {
  eprosima::fastdds::dds::PublicationMatchedStatus st;
  w->get_publication_matched_status(st);
  return st.current_count >= at_least;
}

bool reader_matched(eprosima::fastdds::dds::DataReader* r) {
  eprosima::fastdds::dds::SubscriptionMatchedStatus st;
  r->get_subscription_matched_status(st);
  return st.current_count >= 1;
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
  auto node = join(plant, "vandal");
  const auto limits = wire::limits_for(plant.config());
  // In the carousel's partition, which the manager and every linear element
  // hear, and in one of no agent.
  const wire::Node::Partitions forged{"carousel", "forged"};
  auto reports = node->writer<wire::Report>(wire::topics::kReport, wire::qos::stream_writer(), nullptr, forged);
  auto statuses = node->writer<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_writer(limits),
                                                  nullptr, forged);
  // Matched first: a volatile sample written before would simply be lost.
  const int hearers = 1 + plant.config().columns;  // the manager and every linear element
  ASSERT_TRUE(eventually(
      [&] { return writer_matched(reports.raw(), hearers) && writer_matched(statuses.raw(), hearers); }, 10s));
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

// Someone who records the bus writes the commands the manager sent a
// gripper again, in its partition: the gripper runs each action id once
// (agent_loop.hpp), reports nothing new, and the plant goes on serving with
// its belief and the agents' truth the same.
TEST_F(Hostile, AReplayedCommandRunsOnceAndServingGoesOn) {
  Plant& plant = *plant_;
  auto node = join(plant, "replayer");
  const wire::Node::Partitions partition = wire::partition_of(core::linear_element(0));
  auto recorder = node->reader<wire::Command>(wire::topics::kCommand, wire::qos::stream_reader(), nullptr, partition);
  auto reports = node->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), nullptr, partition);
  ASSERT_TRUE(eventually([&] { return reader_matched(recorder.raw()) && reader_matched(reports.raw()); }, 10s))
      << "the manager's command writer and the gripper's report writer";
  std::this_thread::sleep_for(500ms);  // they matched us too: nothing volatile is lost

  // Every command the gripper is sent and every report it writes, as they
  // come (the housekeeper may send it more at any time).
  std::vector<wire::Command> sent;
  std::map<std::uint64_t, int> reported;  // by action id
  const auto drain = [&] {
    for (auto& c : recorder.take()) sent.push_back(c);
    for (auto& r : reports.take()) ++reported[r.action().action_id()];
  };
  const auto all_reported = [&] {
    return std::all_of(sent.begin(), sent.end(), [&](const wire::Command& c) { return reported[c.action_id()] > 0; });
  };
  const auto played = plant.play("replay-victim", 3, 10);  // disc 10 is on column 0
  ASSERT_TRUE(std::holds_alternative<std::uint64_t>(played)) << std::get<core::Rejection>(played).reason;
  const auto playing = plant.wait_for(std::get<std::uint64_t>(played), RequestState::Playing, 30s);
  ASSERT_TRUE(playing && static_cast<RequestState>(playing->state()) == RequestState::Playing);
  ASSERT_TRUE(eventually(
      [&] {
        drain();
        return all_reported();
      },
      10s));
  const std::vector<wire::Command> recorded = sent;
  ASSERT_FALSE(recorded.empty()) << "the gripper's commands were heard";

  // Written again as they were, where the gripper and the carousel (its
  // interlock peer) hear them.
  auto replayer = node->writer<wire::Command>(wire::topics::kCommand, wire::qos::stream_writer(), nullptr, partition);
  ASSERT_TRUE(eventually([&] { return writer_matched(replayer.raw(), 2); }, 10s));
  const auto replayed_at = std::chrono::system_clock::now();
  for (const wire::Command& c : recorded) ASSERT_TRUE(replayer.write(c));

  const std::string log = plant.processes().log_path("linear_element_0");
  for (const wire::Command& c : recorded) {
    const std::string line = "command " + std::to_string(c.action_id()) + " replayed: ignored";
    EXPECT_TRUE(eventually([&] { return read_text(log).find(line) != std::string::npos; }, 10s)) << line;
  }
  std::this_thread::sleep_for(1s);  // a second report would have come by now
  drain();
  for (const wire::Command& c : recorded)
    EXPECT_EQ(reported[c.action_id()], 1) << "action " << c.action_id() << " ran once, its report written once";
  EXPECT_FALSE(logged_at(plant.processes().log_path("manager"), "ignored a report", replayed_at))
      << "no report came for a command the manager did not send";
  std::cout << "[ figures  ] " << recorded.size() << " commands of linear_element/0 replayed, each ignored\n";

  plant.stop("replay-victim");
  expect_still_serving(plant, "after-replay", 5, 15);  // column 0 again
  auto audit = plant.mhmctl({"audit"});
  EXPECT_NE(audit.out.find("no differences"), std::string::npos) << audit.out;
}

// What mhm_foreign_client (tests/support/foreign) printed for its request.
struct ForeignReply {
  bool answered{false};
  std::string client;
  bool ok{false};
  int code{-1};
  std::string reason;
  std::string output;  // all of it, for a failure message
};

constexpr int kPlayKind = 0;  // UserRequest.kind (idl/WIRE.md)
constexpr int kStopKind = 1;

ForeignReply foreign_request(Plant& plant, const std::string& client, int kind, const std::string& user, int post,
                             int disc) {
  const auto run = run_command(
      MHM_FOREIGN_CLIENT_BIN,
      {"--domain", std::to_string(plant.domain()), "--client", client, "--seq", "1", "--kind", std::to_string(kind),
       "--user", user, "--post", std::to_string(post), "--disc", std::to_string(disc)},
      plant.dir(), 40s);
  ForeignReply r;
  r.output = "exit " + std::to_string(run.code) + ": " + run.out + run.err;
  std::istringstream in(run.out);
  std::string word, ok, code;
  std::size_t size = 0;
  if (!(in >> word >> size >> r.client >> ok >> code) || word != "reply") return r;
  r.answered = true;
  r.ok = ok == "ok=1";
  r.code = std::stoi(code.substr(code.find('=') + 1));
  std::getline(in, r.reason);
  return r;
}

// A client whose strings are unbounded (another vendor's DDS matches the
// type by its name) sends names longer than the wire's string<64>; Fast DDS
// cuts them to 64 characters, so two names that share their first 64 would
// become one. A name at the bound is refused with the reason, so they never
// are; a shorter name that starts the same is another user, served as such.
TEST_F(Hostile, ANameLongerThanTheWiresBoundIsRefusedAndNeverMerged) {
  Plant& plant = *plant_;
  const std::string shared(64, 'n');  // the first 64 characters of two users' names
  const auto refused = [](const ForeignReply& r, const std::string& client, const std::string& what) {
    ASSERT_TRUE(r.answered) << r.output;
    EXPECT_EQ(r.client, client);
    EXPECT_FALSE(r.ok) << r.output;
    EXPECT_EQ(r.code, static_cast<int>(RejectReason::Malformed)) << r.output;
    EXPECT_NE(r.reason.find("the " + what + " name has 64 characters or more"), std::string::npos) << r.output;
  };

  // A 100-character user: refused, the reply to the client's own name.
  refused(foreign_request(plant, "foreign-1", kPlayKind, shared + std::string(36, 'a'), 3, 10), "foreign-1", "user");
  // Another 100-character user with the same first 64: cut, it would be
  // the first one and could stop its play; refused too.
  refused(foreign_request(plant, "foreign-2", kStopKind, shared + std::string(36, 'b'), 0, 0), "foreign-2", "user");
  // A 100-character client name: the reply can only go to its first 64
  // characters (the wire carries no more), a name that no client the
  // manager answers can have; the client does not recognise it as its own.
  const std::string long_client = "foreign-client-" + std::string(85, 'c');
  refused(foreign_request(plant, long_client, kPlayKind, "short-user", 3, 10), long_client.substr(0, 64), "client");

  // A user whose 63-character name starts the longer ones is served, and a
  // longer name that starts with it touches nothing of its.
  const std::string user63 = shared.substr(0, 63);
  const auto played = plant.play(user63, 4, 11);
  ASSERT_TRUE(std::holds_alternative<std::uint64_t>(played)) << std::get<core::Rejection>(played).reason;
  const auto id = std::get<std::uint64_t>(played);
  const auto playing = plant.wait_for(id, RequestState::Playing, 30s);
  ASSERT_TRUE(playing && static_cast<RequestState>(playing->state()) == RequestState::Playing);
  refused(foreign_request(plant, "foreign-3", kStopKind, user63 + std::string(37, 'x'), 0, 0), "foreign-3", "user");
  EXPECT_FALSE(plant.wait_for(id, RequestState::Done, 2s)) << "stopped by another user's name";

  plant.stop(user63);
  expect_still_serving(plant, "after-foreign", 6, 13);
}

}  // namespace
}  // namespace mhm::testing
