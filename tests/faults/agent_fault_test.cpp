// Agents killed with SIGKILL during a loaded run are noticed within their
// liveliness lease, users get clear statuses, and a restarted agent (its
// own record in --state-file) is back in service; injected faults (fail,
// hang, jam) are detected and the users told; mhmctl service and audit.

#include <signal.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "faults_support.hpp"

namespace mhm::testing {
namespace {

using SysClock = std::chrono::system_clock;

PlantOptions quiet_plant() {
  PlantOptions o;
  o.agent_state_files = true;
  o.edit_config = [](YAML::Node& n) { n["housekeeper"]["enabled"] = false; };
  return o;
}

// A disc the manager believes is on a shelf of `column`, or -1.
int disc_in_column(Plant& plant, int column, int skip = 0) {
  const auto s = plant.fresh_snapshot();
  if (!s) return -1;
  for (std::size_t d = 0; d < s->disc_place().size(); ++d) {
    const auto& p = s->disc_place()[d];
    if (p.kind() == static_cast<std::uint8_t>(core::PlaceKind::Shelf) && p.column() == column && skip-- == 0)
      return static_cast<int>(d);
  }
  return -1;
}

bool listed_out_of_service(Plant& plant, const std::string& agent) {
  const auto s = plant.fresh_snapshot();
  if (!s) return false;
  return std::any_of(s->out_of_service().begin(), s->out_of_service().end(), [&](const wire::AgentRef& a) {
    return core::to_string(core::AgentId{static_cast<core::AgentKind>(a.kind()), a.index()}) == agent;
  });
}

std::string reason_of(const std::variant<std::uint64_t, core::Rejection>& r, Plant& plant) {
  if (const auto* no = std::get_if<core::Rejection>(&r)) return "rejected: " + no->reason;
  const auto s = plant.client().status(std::get<std::uint64_t>(r));
  return s ? core::to_string(static_cast<RequestState>(s->state())) + std::string(": ") + s->reason().to_string() : "";
}

// `user` at `post` asks for a disc of `column` (the `skip`-th on its
// shelves) and hears it playing.
::testing::AssertionResult plays_from_column(Plant& plant, const std::string& user, int post, int column,
                                             int skip = 0) {
  const int disc = disc_in_column(plant, column, skip);
  if (disc < 0) return ::testing::AssertionFailure() << "no disc on a shelf of column " << column;
  const auto r = plant.play(user, post, disc);
  if (!std::holds_alternative<std::uint64_t>(r)) return ::testing::AssertionFailure() << reason_of(r, plant);
  const auto s = plant.wait_for(std::get<std::uint64_t>(r), RequestState::Playing, 30s);
  if (!s)
    return ::testing::AssertionFailure() << "disc " << disc << " not playing within 30 s: " << reason_of(r, plant);
  if (static_cast<RequestState>(s->state()) != RequestState::Playing)
    return ::testing::AssertionFailure() << "disc " << disc << ": " << s->reason().to_string();
  return ::testing::AssertionSuccess();
}

struct Victim {
  std::string process;  // in the Plant
  std::string agent;    // as the manager names it
};

TEST(AgentKilled, EachKindIsNoticedWithinTheLeaseAndComesBackInService) {
  Plant plant(test_name(), quiet_plant());
  ASSERT_EQ(plant.start(), "");
  StatusLog log;
  log.attach(plant.client());
  Listeners users(plant, 8, 7);
  // Column 2 serves before its gripper is killed.
  ASSERT_TRUE(plays_from_column(plant, "warm", 27, 2, 2));
  plant.stop("warm");
  const std::vector<Victim> victims{{"linear_element_2", "linear_element/2"},
                                    {"player_4", "player/4"},
                                    {"carousel", "carousel"},
                                    {"switching_matrix", "switching_matrix"}};
  std::vector<std::string> figures;
  for (const Victim& v : victims) {
    for (int i = 0; i < 20; ++i) {  // load first
      users.act(true);
      std::this_thread::sleep_for(50ms);
    }
    const auto killed = SysClock::now() - 1ms;  // the log has millisecond stamps
    plant.processes().signal(v.process, SIGKILL);
    // Noticed: its liveliness lost ("is gone"), or a command of it timed out first.
    std::optional<SysClock::time_point> noticed;
    const std::string manager_log = plant.processes().log_path("manager");
    ASSERT_TRUE(eventually(
        [&] {
          users.act(true);
          const auto gone = logged_at(manager_log, v.agent + " is gone", killed);
          const auto out = logged_at(manager_log, v.agent + " out of service", killed);
          if (gone && out)
            noticed = std::min(*gone, *out);
          else
            noticed = gone ? gone : out;
          return noticed.has_value();
        },
        10s, 50ms))
        << v.agent << " never noticed dead; see " << manager_log;
    const double notice_s = std::chrono::duration<double>(*noticed - killed).count();
    // The goal of issue 5: the manager counts an agent dead 1 s after its
    // latest status (AgentDirectory), written at most 200 ms before the death;
    // the rest is the manager's margin.
    EXPECT_LT(notice_s, 1.5) << v.agent;
    EXPECT_TRUE(eventually([&] { return listed_out_of_service(plant, v.agent); }, 3s)) << v.agent;

    if (v.process == "linear_element_2") {  // its column's discs: a clear answer, no hang
      const int disc = disc_in_column(plant, 2);
      ASSERT_GE(disc, 0);
      const auto r = plant.play("asker", 29, disc);
      std::this_thread::sleep_for(300ms);
      const std::string why = reason_of(r, plant);
      EXPECT_FALSE(why.empty());
      figures.push_back("a play for disc " + std::to_string(disc) + " of the dead column: " + why);
    }

    const auto relaunched = SysClock::now() - 1ms;
    plant.relaunch(v.process);
    EXPECT_TRUE(eventually(
        [&] { return logged_at(plant.processes().log_path("manager"), v.agent + " is alive", relaunched).has_value(); },
        10s))
        << v.agent << " not seen again";
    EXPECT_TRUE(eventually([&] { return !listed_out_of_service(plant, v.agent); }, 5s)) << v.agent << " not back";
    figures.push_back(v.agent + " noticed dead after " + std::to_string(notice_s) + " s");
  }
  // Back in service means serving: a disc of column 2 plays.
  plant.stop("asker");
  ASSERT_TRUE(plays_from_column(plant, "after", 28, 2, 1));
  plant.stop("after");
  ASSERT_TRUE(users.drain(40s)) << users.open_requests();
  expect_ended_properly(users.accepted(), plant.client(), log);
  for (const auto& f : figures) std::cout << "[ figures  ] " << f << "\n";
}

// A board that stalls (or a link that drops) past the lease is taken for dead
// by the manager while the agent itself may never notice: often only one
// side's participant lease expires, so the agent sees no change and sends
// nothing new. It must come back in service by itself once it runs again,
// with no restart and no operator. SIGSTOP freezes the whole process.
TEST(AgentStalled, AnAgentFrozenPastItsLeaseComesBackInServiceByItself) {
  Plant plant(test_name(), quiet_plant());
  ASSERT_EQ(plant.start(), "");
  const std::string manager_log = plant.processes().log_path("manager");
  const std::vector<Victim> victims{{"linear_element_1", "linear_element/1"},
                                    {"player_7", "player/7"},
                                    {"carousel", "carousel"},
                                    {"linear_element_3", "linear_element/3"},
                                    {"switching_matrix", "switching_matrix"}};
  std::vector<std::string> figures;
  for (const Victim& v : victims) {
    const auto frozen = SysClock::now() - 1ms;
    plant.processes().signal(v.process, SIGSTOP);
    const bool noticed =
        eventually([&] { return logged_at(manager_log, v.agent + " is gone", frozen).has_value(); }, 5s, 50ms);
    std::this_thread::sleep_for(500ms);  // well past the 1 s status lease
    plant.processes().signal(v.process, SIGCONT);
    ASSERT_TRUE(noticed) << v.agent << " frozen, never taken for dead; see " << manager_log;
    const auto resumed = SysClock::now();
    EXPECT_TRUE(eventually([&] { return !listed_out_of_service(plant, v.agent); }, 10s))
        << v.agent << " runs again but is not back in service; see " << manager_log;
    figures.push_back(v.agent + " back in service " +
                      std::to_string(std::chrono::duration<double>(SysClock::now() - resumed).count()) +
                      " s after it resumed");
  }
  for (const int column : {1, 3}) {  // back in service means serving, through the carousel's column too
    const std::string user = "thawed" + std::to_string(column);
    ASSERT_TRUE(plays_from_column(plant, user, column, column));
    plant.stop(user);
  }
  for (const auto& f : figures) std::cout << "[ figures  ] " << f << "\n";
}

// Frozen past the DDS participant lease (10 s, idl/src/node.cpp) too: the
// others drop its participant, and Fast DDS may never deliver its statuses
// again (2 or 3 agents in 5 stayed out); the agent sees its own stall and
// joins again as a new participant.
TEST(AgentStalled, PastTheParticipantLeaseItJoinsAgainAndComesBack) {
  Plant plant(test_name(), quiet_plant());
  ASSERT_EQ(plant.start(), "");
  const std::string manager_log = plant.processes().log_path("manager");
  const std::vector<Victim> victims{{"linear_element_2", "linear_element/2"}, {"player_10", "player/10"}};
  for (const Victim& v : victims) {
    plant.processes().signal(v.process, SIGSTOP);
    std::this_thread::sleep_for(11500ms);
    plant.processes().signal(v.process, SIGCONT);
    const auto resumed = SysClock::now();
    EXPECT_TRUE(eventually([&] { return !listed_out_of_service(plant, v.agent); }, 20s))
        << v.agent << " runs again but is not back in service; see " << manager_log;
    const std::string agent_log = read_text(plant.processes().log_path(v.process));
    EXPECT_NE(agent_log.find("joining again as a new participant"), std::string::npos) << agent_log;
    std::cout << "[ figures  ] " << v.agent << " back in service "
              << std::chrono::duration<double>(SysClock::now() - resumed).count() << " s after it resumed\n";
  }
  // A peer that had dropped a victim's old participant and hears it again
  // joins again itself (wire::LinkWatch: it cannot tell that stall from a
  // link lost one way), and is out of service for that moment.
  EXPECT_TRUE(eventually(
      [&] {
        const auto s = plant.fresh_snapshot();
        return s && s->out_of_service().empty();
      },
      20s))
      << "not every agent back in service; see " << manager_log;
  EXPECT_TRUE(plays_from_column(plant, "thawed", 4, 2));
}

TEST(InjectedFault, FailHangAndJamAreDetectedAndTheUsersTold) {
  Plant plant(test_name(), quiet_plant());
  ASSERT_EQ(plant.start(), "");
  struct Case {
    const char* what;
    int column;
    std::function<void()> inject;
  };
  const std::vector<Case> cases{
      {"fail-next on linear_element/1", 1, [&] { plant.processes().signal("linear_element_1", SIGUSR1); }},
      {"hang-next on linear_element/3", 3, [&] { plant.processes().signal("linear_element_3", SIGUSR2); }},
      {"jam of linear_element/4", 4,
       [&] {
         plant.processes().signal("linear_element_4", SIGKILL);
         std::this_thread::sleep_for(200ms);
         plant.relaunch("linear_element_4", {"--inject", "jam"});
         std::this_thread::sleep_for(1500ms);
       }},
  };
  int post = 0;
  for (const Case& c : cases) {
    c.inject();
    const int disc = disc_in_column(plant, c.column);
    ASSERT_GE(disc, 0);
    const std::string user = "u" + std::to_string(post);
    const auto r = plant.play(user, post++, disc);
    if (const auto* no = std::get_if<core::Rejection>(&r)) {
      EXPECT_FALSE(no->reason.empty()) << c.what;
      std::cout << "[ figures  ] " << c.what << ": rejected: " << no->reason << "\n";
      continue;
    }
    const auto id = std::get<std::uint64_t>(r);
    // Retried and served, or ended with a reason, or waiting with what it
    // waits for: never silent.
    auto s = plant.wait_for(id, RequestState::Playing, 20s);
    if (!s) s = plant.client().status(id);
    ASSERT_TRUE(s.has_value()) << c.what << ": no status at all";
    const auto state = static_cast<RequestState>(s->state());
    EXPECT_NE(state, RequestState::Done) << c.what;
    EXPECT_FALSE(s->reason().to_string().empty()) << c.what << ": " << core::to_string(state);
    std::cout << "[ figures  ] " << c.what << ": " << core::to_string(state) << ": " << s->reason().to_string() << "\n";
    if (state == RequestState::Playing) plant.stop(user);
  }
}

TEST(Maintenance, ServiceOutAndInReassignsWorkAndAuditFindsNothingWrong) {
  Plant plant(test_name(), quiet_plant());
  ASSERT_EQ(plant.start(), "");
  auto out = plant.mhmctl({"service", "--agent", "linear_element/1", "out"});
  ASSERT_EQ(out.code, 0) << out.err;
  EXPECT_TRUE(eventually([&] { return listed_out_of_service(plant, "linear_element/1"); }, 3s));
  const int disc = disc_in_column(plant, 1);
  ASSERT_GE(disc, 0);
  const auto r = plant.play("m1", 3, disc);
  std::this_thread::sleep_for(500ms);
  const std::string why = reason_of(r, plant);
  EXPECT_FALSE(why.empty());
  std::cout << "[ figures  ] a play for disc " << disc << " while linear_element/1 is out: " << why << "\n";
  EXPECT_EQ(plant.mhmctl({"service", "--agent", "linear_element/1", "in"}).code, 0);
  EXPECT_TRUE(eventually([&] { return !listed_out_of_service(plant, "linear_element/1"); }, 3s));
  if (const auto* id = std::get_if<std::uint64_t>(&r)) {
    const auto s = plant.wait_for(*id, RequestState::Playing, 30s);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(static_cast<RequestState>(s->state()), RequestState::Playing) << s->reason().to_string();
  }
  auto audit = plant.mhmctl({"audit"});
  ASSERT_EQ(audit.code, 0) << audit.err;
  EXPECT_NE(audit.out.find("no differences"), std::string::npos) << audit.out;
  EXPECT_NE(audit.out.find("22 of 22 agents reported"), std::string::npos) << audit.out;
}

}  // namespace
}  // namespace mhm::testing
