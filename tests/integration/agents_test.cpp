// Agent processes over loopback DDS, each test on its own domain: commands
// in, reports and status out, a refusal, a malformed command, injected
// faults, hand-off mirroring between agents, and liveliness lost on a kill.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/convert.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"
#include "eventually.hpp"
#include "process_group.hpp"

namespace mhm {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace dds = eprosima::fastdds::dds;

using testing::eventually;

// An agent process in a group of its own (tests/support): it cannot outlive
// the test and is stopped when the object goes.
class Process {
 public:
  Process(const std::string& binary, const std::vector<std::string>& args, const std::string& name)
      : group_("/tmp"), name_(name) {
    std::filesystem::remove(group_.log_path(name));  // this run's log only
    group_.start(name, binary, args);
  }
  void signal(int sig) { group_.signal(name_, sig); }
  void kill_hard() {
    signal(SIGKILL);
    (void)group_.wait_exit(name_, 3s);
  }

 private:
  testing::ProcessGroup group_;
  std::string name_;
};

std::string plant_file() { return MHM_PLANT_YAML; }
std::string agent_binary(const std::string& kind) { return std::string(MHM_AGENTS_DIR) + "/mhm_" + kind; }

// The manager's side of the wire, by hand.
class Bench {
 public:
  explicit Bench(int domain) : domain_(domain) {
    cfg_ = std::get<core::PlantConfig>(core::load_plant_config(plant_file()));
    wire::NodeOptions o;
    o.name = "agents_test";
    o.domain = domain;
    node_ = std::move(std::get<std::unique_ptr<wire::Node>>(wire::Node::create(o)));
    const auto limits = wire::limits_for(cfg_);
    // A stand-in manager: it writes in every agent's partition and hears them all.
    commands_ = node_->writer<wire::Command>(wire::topics::kCommand, wire::qos::stream_writer(), nullptr,
                                             wire::every_agent_partition(cfg_));
    reports_ =
        node_->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), nullptr, wire::kEveryAgent);
    statuses_ = node_->reader<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_reader(limits),
                                                 nullptr, wire::kEveryAgent);
  }

  std::unique_ptr<Process> start(const std::string& kind, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--config", plant_file(), "--domain", std::to_string(domain_), "--time-scale", "50"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string name = "mhm_agents_test_" + std::to_string(domain_) + "_" + kind;
    for (const auto& e : extra) name += "_" + e;
    return std::make_unique<Process>(agent_binary(kind), args, name);
  }

  // Waits until `n` agent processes read our commands.
  // Both ends: a volatile sample written before the agent's reader has
  // matched our writer is lost, so our side's count alone is not enough; the
  // agents' statuses say what their command readers matched.
  bool wait_matched(int n) {
    std::set<std::pair<int, int>> hearing;  // agents whose command reader matched a writer
    return eventually(
        [&] {
          dds::PublicationMatchedStatus pub;
          commands_.raw()->get_publication_matched_status(pub);
          dds::SubscriptionMatchedStatus sub;
          reports_.raw()->get_subscription_matched_status(sub);
          for (auto& s : statuses_.take())
            for (const auto& m : s.matched())
              if (m.command_writers() > 0) hearing.insert({s.kind(), s.index()});
          return pub.current_count >= n && sub.current_count >= n && static_cast<int>(hearing.size()) >= n;
        },
        5s);
  }

  void send(const core::Action& a) { ASSERT_TRUE(commands_.write(wire::to_wire(a))); }
  void send_raw(const wire::Command& c) { ASSERT_TRUE(commands_.write(c)); }

  std::optional<wire::Report> report_for(core::ActionId id, std::chrono::milliseconds within = 3s) {
    std::optional<wire::Report> found;
    eventually(
        [&] {
          for (auto& r : reports_.take()) {
            if (r.action().action_id() == id) found = r;
          }
          return found.has_value();
        },
        within);
    return found;
  }

  // The latest status of `agent` satisfying `pred`.
  std::optional<wire::AgentStatus> status_where(core::AgentId agent,
                                                const std::function<bool(const wire::AgentStatus&)>& pred,
                                                std::chrono::milliseconds within = 5s) {
    std::optional<wire::AgentStatus> found;
    eventually(
        [&] {
          for (auto& s : statuses_.take()) {
            if (s.kind() == static_cast<uint8_t>(agent.kind) && s.index() == agent.index && pred(s)) found = s;
          }
          return found.has_value();
        },
        within);
    return found;
  }

  int alive_writers() const {
    dds::LivelinessChangedStatus st;
    statuses_.raw()->get_liveliness_changed_status(st);
    return st.alive_count;
  }

  const core::PlantConfig& cfg() const { return cfg_; }

 private:
  int domain_;
  core::PlantConfig cfg_;
  std::unique_ptr<wire::Node> node_;
  wire::Writer<wire::Command> commands_;
  wire::Reader<wire::Report> reports_;
  wire::Reader<wire::AgentStatus> statuses_;
};

core::Action move(int column, int level, core::ActionId id) {
  core::Action a;
  a.id = id;
  a.kind = core::ActionKind::Move;
  a.agent = core::linear_element(column);
  a.level = level;
  return a;
}

core::Action pick(int column, core::Place from, core::DiscId disc, core::ActionId id) {
  core::Action a;
  a.id = id;
  a.kind = core::ActionKind::Pick;
  a.agent = core::linear_element(column);
  a.place = from;
  a.disc = disc;
  return a;
}

std::string reason(const wire::Report& r) { return r.reason().to_string(); }

TEST(Agents, LinearElementExecutesRefusesAndDiesVisibly) {
  Bench bench(201);
  auto agent = bench.start("linear_element", {"--id", "0"});
  ASSERT_TRUE(bench.wait_matched(1));
  // Its first status: factory layout, disc 5*l on level l of column 0.
  auto first = bench.status_where(core::linear_element(0), [](const auto&) { return true; });
  ASSERT_TRUE(first);
  ASSERT_EQ(first->contents().size(), 100u);
  EXPECT_EQ(first->contents()[3], 15);
  EXPECT_EQ(first->holding(), -1);

  bench.send(move(0, 3, 1));
  auto r1 = bench.report_for(1);
  ASSERT_TRUE(r1);
  EXPECT_TRUE(r1->ok()) << reason(*r1);

  bench.send(pick(0, core::shelf_place(0, 3), 15, 2));
  auto r2 = bench.report_for(2);
  ASSERT_TRUE(r2);
  EXPECT_TRUE(r2->ok()) << reason(*r2);
  EXPECT_TRUE(bench.status_where(core::linear_element(0), [](const auto& s) { return s.holding() == 15; }));

  // A physically impossible command is refused with the reason.
  bench.send(pick(0, core::shelf_place(0, 3), 15, 3));
  auto r3 = bench.report_for(3);
  ASSERT_TRUE(r3);
  EXPECT_FALSE(r3->ok());
  EXPECT_NE(reason(*r3).find("already holds disc 15"), std::string::npos) << reason(*r3);

  // A malformed command addressed to it is answered, naming the problem.
  wire::Command bad = wire::to_wire(move(0, 4, 4));
  bad.kind(77);
  bench.send_raw(bad);
  auto r4 = bench.report_for(4);
  ASSERT_TRUE(r4);
  EXPECT_FALSE(r4->ok());
  EXPECT_NE(reason(*r4).find("action kind 77 is unknown"), std::string::npos) << reason(*r4);

  // Commands for another agent are not its business.
  bench.send(move(1, 4, 5));
  EXPECT_FALSE(bench.report_for(5, 300ms));

  // SIGUSR1 arms fail-next: the next action fails, the one after succeeds.
  agent->signal(SIGUSR1);
  std::this_thread::sleep_for(200ms);
  bench.send(move(0, 10, 6));
  auto r6 = bench.report_for(6);
  ASSERT_TRUE(r6);
  EXPECT_FALSE(r6->ok());
  EXPECT_NE(reason(*r6).find("injected"), std::string::npos) << reason(*r6);
  bench.send(move(0, 10, 7));
  auto r7 = bench.report_for(7);
  ASSERT_TRUE(r7);
  EXPECT_TRUE(r7->ok()) << reason(*r7);

  // Killed, it is noticed within the 1 s lease (plus a margin for the test).
  ASSERT_TRUE(eventually([&] { return bench.alive_writers() == 1; }, 2s));
  const auto killed_at = Clock::now();
  agent->kill_hard();
  ASSERT_TRUE(eventually([&] { return bench.alive_writers() == 0; }, 3s));
  const auto noticed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - killed_at);
  EXPECT_LT(noticed.count(), 1500) << "liveliness lost after " << noticed.count() << " ms";
  std::printf("liveliness lost %lld ms after SIGKILL\n", static_cast<long long>(noticed.count()));
}

TEST(Agents, HangNextAndJamFromTheCommandLine) {
  Bench bench(202);
  auto hang = bench.start("linear_element", {"--id", "1", "--inject", "hang-next"});
  auto jam = bench.start("linear_element", {"--id", "2", "--inject", "jam"});
  ASSERT_TRUE(bench.wait_matched(2));
  bench.send(move(1, 5, 10));
  EXPECT_FALSE(bench.report_for(10, 500ms)) << "a hung action never reports";
  bench.send(move(1, 5, 11));
  auto r11 = bench.report_for(11);
  ASSERT_TRUE(r11);
  EXPECT_TRUE(r11->ok()) << reason(*r11);

  bench.send(move(2, 5, 12));
  auto r12 = bench.report_for(12);
  ASSERT_TRUE(r12);
  EXPECT_FALSE(r12->ok());
  EXPECT_NE(reason(*r12).find("jammed"), std::string::npos) << reason(*r12);
  EXPECT_TRUE(bench.status_where(core::linear_element(2), [](const auto& s) {
    return s.state() == static_cast<uint8_t>(wire::AgentState::Jammed);
  }));
}

// The player learns from the gripper's report that a disc is on its tray,
// and the gripper learns from the player's eject that it can pick it back.
TEST(Agents, HandOffsAreMirroredBetweenPeers) {
  Bench bench(203);
  auto gripper = bench.start("linear_element", {"--id", "0"});
  auto player = bench.start("player", {"--id", "0"});
  ASSERT_TRUE(bench.wait_matched(2));
  ASSERT_TRUE(bench.status_where(core::player(0), [](const auto&) { return true; }));
  const int tray_level = bench.cfg().player_level(0);
  const core::Place tray = core::player_place(0, 0);

  core::ActionId id = 100;
  auto expect_ok = [&](const core::Action& a) {
    bench.send(a);
    auto r = bench.report_for(a.id);
    ASSERT_TRUE(r) << "no report for action " << a.id;
    EXPECT_TRUE(r->ok()) << "action " << a.id << ": " << reason(*r);
  };
  auto player_action = [&](core::ActionKind k) {
    core::Action a;
    a.id = ++id;
    a.kind = k;
    a.agent = core::player(0);
    a.disc = 0;
    return a;
  };
  // Loading an empty player is refused: it has no disc on its tray.
  bench.send(player_action(core::ActionKind::Load));
  auto refused = bench.report_for(id);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->ok());

  expect_ok(pick(0, core::shelf_place(0, 0), 0, ++id));
  expect_ok(move(0, tray_level, ++id));
  core::Action place = pick(0, tray, 0, ++id);
  place.kind = core::ActionKind::Place;
  expect_ok(place);
  expect_ok(player_action(core::ActionKind::Load));
  expect_ok(player_action(core::ActionKind::Play));
  EXPECT_TRUE(bench.status_where(core::player(0), [](const auto& s) {
    return s.contents().size() == 2 && s.contents()[0] == 0 &&
           s.contents()[1] == static_cast<int32_t>(core::PlayerMode::Playing);
  }));
  expect_ok(player_action(core::ActionKind::Eject));
  expect_ok(pick(0, tray, 0, ++id));
  EXPECT_TRUE(bench.status_where(core::linear_element(0), [](const auto& s) { return s.holding() == 0; }));
}

}  // namespace
}  // namespace mhm
