// AgentDirectory without DDS: readiness from the facts the listeners post,
// and the verdict on silence as deadlines of the service loop.

#include "mhm/manager_dds/agent_directory.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "mhm/wire/partitions.hpp"

namespace mhm::manager_dds {
namespace {
using namespace std::chrono_literals;

// Participant `n` of host `host`: Fast DDS's vendor id, then the host id.
Participant participant(std::uint8_t n, std::uint8_t host = 0) {
  return Participant{0x01, 0x0f, host, 0x00, 0, 0, 0, 0, n};
}

bool became(const std::vector<Readiness>& changes, core::AgentId a, bool ready) {
  return std::any_of(changes.begin(), changes.end(),
                     [&](const Readiness& r) { return r.agent == a && r.ready == ready; });
}

const auto kManager = participant(100);

// The manager's side of agent `a`'s links, as participant `p`: its report
// writer and its command reader in each partition it reads.
void matched_by_manager(AgentDirectory& d, const core::PlantConfig& cfg, const Participant& p, core::AgentId a) {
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

// Agents `board` on host 7 (not the manager's), each heard once at kT0 as
// participant 1, 2, ... of that host.
void board_heard(AgentDirectory& d, const core::PlantConfig& cfg, const std::vector<core::AgentId>& board) {
  for (std::size_t i = 0; i < board.size(); ++i) {
    const auto p = participant(static_cast<std::uint8_t>(i + 1), 7);
    matched_by_manager(d, cfg, p, board[i]);
    (void)d.saw_status(p, board[i], kHearsOne, kT0);
  }
}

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

// Alive while its statuses come. Expiry is a deadline the service loop
// asks for: half a lease after the latest status the agent is suspect (not
// told), a lease after it gone; the next status (same participant, same
// matches) brings it back.
TEST(AgentDirectory, AnAgentWhoseStatusesStopIsSuspectThenGoneAtItsDeadlinesAndBackWithTheNextOne) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto player = core::player(3);
  const auto p = participant(1);
  EXPECT_EQ(d.next_deadline(), AgentDirectory::Clock::time_point::max()) << "nobody to watch yet";
  (void)d.report_writer(p, true);
  (void)d.command_reader(p, player, true);
  EXPECT_TRUE(became(d.saw_status(p, player, kHearsOne, kT0), player, true));
  EXPECT_EQ(d.next_deadline(), kT0 + kLease / 2);
  EXPECT_TRUE(d.judge(kT0 + 400ms).empty());
  EXPECT_TRUE(d.saw_status(p, player, kHearsOne, kT0 + 400ms).empty()) << "renewed";
  EXPECT_EQ(d.next_deadline(), kT0 + 900ms);
  EXPECT_TRUE(d.judge(kT0 + 900ms).empty()) << "suspect, still in service";
  EXPECT_TRUE(d.suspect(player));
  EXPECT_EQ(d.next_deadline(), kT0 + 1400ms) << "its verdict";
  EXPECT_TRUE(d.judge(kT0 + 1399ms).empty()) << "a status not yet a lease old still counts";
  EXPECT_TRUE(became(d.judge(kT0 + 1400ms), player, false));
  EXPECT_EQ(d.next_deadline(), AgentDirectory::Clock::time_point::max());
  EXPECT_TRUE(d.judge(kT0 + 5s).empty()) << "told once";
  EXPECT_FALSE(d.never_seen(player)) << "gone, not never seen";
  EXPECT_TRUE(became(d.saw_status(p, player, kHearsOne, kT0 + 6s), player, true))
      << "its matches were kept: back with its next status";
  EXPECT_FALSE(d.suspect(player));
}

// The loop woke late (a long store call, a starved host): the time past the
// deadline it asked for is nobody's silence.
TEST(AgentDirectory, TheLoopsOwnLagIsNoAgentsSilence) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto player = core::player(3);
  const auto p = participant(1);
  (void)d.report_writer(p, true);
  (void)d.command_reader(p, player, true);
  (void)d.saw_status(p, player, kHearsOne, kT0);
  EXPECT_EQ(d.next_deadline(), kT0 + 500ms) << "what the loop waits for";
  EXPECT_TRUE(d.judge(kT0 + 3s).empty()) << "2.5 s late: the agent has been watched for 0.5 s only";
  EXPECT_TRUE(d.suspect(player)) << "as it was due at the deadline, no more";
  EXPECT_EQ(d.next_deadline(), kT0 + 3500ms) << "its verdict, counted from when the loop woke";
  EXPECT_TRUE(became(d.judge(kT0 + 3500ms), player, false)) << "on time, silence counts again";
}

// The service loop handles every queued fact before it judges, and a
// status counts from when it was handled: an agent whose statuses waited
// in the queue (the manager busy, the agent merely slow) is not dead.
TEST(AgentDirectory, AQueuedStatusHandledBeforeTheVerdictRescuesTheAgent) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto player = core::player(3);
  const auto p = participant(1);
  (void)d.report_writer(p, true);
  (void)d.command_reader(p, player, true);
  (void)d.saw_status(p, player, kHearsOne, kT0);
  EXPECT_TRUE(d.judge(kT0 + 500ms).empty());
  EXPECT_TRUE(d.suspect(player));
  // At its verdict the queue holds a status of it: handled first.
  EXPECT_TRUE(d.saw_status(p, player, kHearsOne, kT0 + 1000ms).empty());
  EXPECT_TRUE(d.judge(kT0 + 1000ms).empty()) << "rescued, never out of service";
  EXPECT_FALSE(d.suspect(player));
}

// Several agents silent together: the host or the network stalls, and
// their verdict waits kHostStallLeases leases; one silent alone is gone
// after one lease.
TEST(AgentDirectory, ManySilentTogetherAreAStallNotDeathsOneByOne) {
  core::PlantConfig cfg;
  AgentDirectory d{cfg, kManager, kLease};
  const std::vector<core::AgentId> players{core::player(1), core::player(2), core::player(3), core::player(4)};
  for (std::size_t i = 0; i < players.size(); ++i) {
    const auto p = participant(static_cast<std::uint8_t>(i + 1));
    matched_by_manager(d, cfg, p, players[i]);
    EXPECT_TRUE(became(d.saw_status(p, players[i], kHearsOne, kT0), players[i], true));
  }
  // player/4 keeps talking; the other three fall silent at once.
  const auto talk = [&](AgentDirectory::Clock::time_point t) {
    (void)d.saw_status(participant(4), players[3], kHearsOne, t);
  };
  for (auto t = kT0 + 200ms; t <= kT0 + 4800ms; t += 200ms) {
    talk(t);
    while (d.next_deadline() <= t) EXPECT_TRUE(d.judge(d.next_deadline()).empty()) << "held at " << (t - kT0).count();
    EXPECT_TRUE(d.judge(t).empty());
  }
  EXPECT_TRUE(d.host_suspected());
  talk(kT0 + 5s);
  const auto verdict = d.judge(kT0 + 5001ms);
  EXPECT_TRUE(became(verdict, players[0], false) && became(verdict, players[1], false) &&
              became(verdict, players[2], false))
      << "still silent after the stall bound: gone";
  EXPECT_FALSE(became(verdict, players[3], false));
  EXPECT_FALSE(d.host_suspected());
}

// A board (a host of its own) whose every agent falls silent while the
// manager hears the others is cut off: its agents are gone at the lease,
// however many they are. Silent on the manager's own host, they wait.
TEST(AgentDirectory, ABoardFallenSilentWholeIsCutOffAndGoneAtTheLease) {
  core::PlantConfig cfg;
  AgentDirectory d{cfg, kManager, kLease};
  const std::vector<core::AgentId> board{core::player(1), core::player(2), core::player(3), core::player(4)};
  const core::AgentId local = core::player(5);
  board_heard(d, cfg, board);
  matched_by_manager(d, cfg, participant(9), local);
  (void)d.saw_status(participant(9), local, kHearsOne, kT0);
  for (auto t = kT0 + 200ms; t <= kT0 + 800ms; t += 200ms) {
    (void)d.saw_status(participant(9), local, kHearsOne, t);
    while (d.next_deadline() <= t) (void)d.judge(d.next_deadline());  // the loop wakes at its deadlines
    (void)d.judge(t);
  }
  EXPECT_TRUE(d.host_cut_off(board[0]));
  EXPECT_FALSE(d.host_suspected()) << "a board cut off is no stall";
  (void)d.saw_status(participant(9), local, kHearsOne, kT0 + 1000ms);
  const auto verdict = d.judge(kT0 + 1000ms);
  for (const auto a : board) EXPECT_TRUE(became(verdict, a, false)) << core::to_string(a) << " gone at the lease";
  EXPECT_FALSE(became(verdict, local, false));
}

// One agent of a board still heard: the board is not cut off, its silent
// agents are starving, and three of them together are a stall.
TEST(AgentDirectory, ABoardWithOneAgentStillHeardIsNotCutOff) {
  core::PlantConfig cfg;
  AgentDirectory d{cfg, kManager, kLease};
  const std::vector<core::AgentId> board{core::player(1), core::player(2), core::player(3), core::player(4)};
  board_heard(d, cfg, board);
  for (auto t = kT0 + 200ms; t <= kT0 + 1600ms; t += 200ms) {
    (void)d.saw_status(participant(4, 7), board[3], kHearsOne, t);
    while (d.next_deadline() <= t) EXPECT_TRUE(d.judge(d.next_deadline()).empty());
    EXPECT_TRUE(d.judge(t).empty());
  }
  EXPECT_FALSE(d.host_cut_off(board[0]));
  EXPECT_TRUE(d.host_suspected());
}

// At start an agent never heard is "not yet seen": not gone, no change to
// tell, and a writer lost before its first status says nothing.
TEST(AgentDirectory, AnAgentNeverSeenIsNotYetSeenNotGone) {
  AgentDirectory d{core::PlantConfig{}, kManager, kLease};
  const auto player = core::player(3);
  EXPECT_TRUE(d.never_seen(player));
  EXPECT_FALSE(d.ready(player));
  EXPECT_TRUE(d.status_lost(participant(1)).empty());
  EXPECT_TRUE(d.judge(kT0 + 10s).empty()) << "no verdict on who was never seen";
  EXPECT_TRUE(d.overdue(kT0 + 20s, 5s).empty());
  (void)d.saw_status(participant(1), player, kHearsOne, kT0 + 10s);
  EXPECT_FALSE(d.never_seen(player));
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
  const auto bring_up = [&](const auto& p, core::AgentId a, MatchedBy m) {
    matched_by_manager(d, cfg, p, a);
    m[kManager] = wire::Matched{static_cast<std::uint16_t>(wire::command_partitions(a, cfg).size()), 1, 0};
    return d.saw_status(p, a, m, kT0);
  };
  EXPECT_TRUE(became(bring_up(participant(3), core::switching_matrix(), {}), core::switching_matrix(), true))
      << "it has no peers";
  EXPECT_TRUE(became(bring_up(pp, player, {}), player, true)) << "no live peer to wait for";
  EXPECT_TRUE(bring_up(pg, gripper, {}).empty()) << "the player is alive: their reports must reach";
  // The player's ends of both links are matched...
  EXPECT_TRUE(d.saw_status(pp, player, MatchedBy{{kManager, {1, 1, 0}}, {pg, {0, 1, 1}}}, kT0).empty())
      << "...not yet the gripper's";
  const auto ready = d.saw_status(pg, gripper, MatchedBy{{kManager, {2, 1, 0}}, {pp, {0, 1, 1}}}, kT0);
  EXPECT_TRUE(became(ready, gripper, true));
  EXPECT_FALSE(became(ready, player, false)) << "the player stays ready";

  // Restarted at once as a new participant, the manager's side matched at
  // once: the links are checked again for it.
  const auto pg2 = participant(4);
  EXPECT_TRUE(became(bring_up(pg2, gripper, {}), gripper, false)) << "a new participant, its links not matched";
  (void)d.saw_status(pp, player, MatchedBy{{kManager, {1, 1, 0}}, {pg2, {0, 1, 1}}}, kT0);
  EXPECT_TRUE(
      became(d.saw_status(pg2, gripper, MatchedBy{{kManager, {2, 1, 0}}, {pp, {0, 1, 1}}}, kT0), gripper, true));
}

// Column 2's first player and its gripper, each its own participant, with
// the manager's side of their links matched; their statuses are the test's.
struct ColumnTwo {
  core::PlantConfig cfg;
  AgentDirectory d{cfg, kManager, kLease};
  const core::AgentId player = core::player(6);
  const core::AgentId gripper = core::linear_element(2);
  const Participant pp = participant(1);
  const Participant pg = participant(2);
  ColumnTwo() {
    matched_by_manager(d, cfg, pp, player);
    matched_by_manager(d, cfg, pg, gripper);
  }
};

// Back from out of service as the same participant (its statuses lapsed),
// an agent is checked again: a peer may have dropped it meanwhile.
TEST(AgentDirectory, AnAgentBackFromOutOfServiceHasItsPeerLinksCheckedAgain) {
  ColumnTwo c;
  (void)c.d.saw_status(c.pp, c.player, MatchedBy{{kManager, {1, 1, 0}}, {c.pg, {0, 1, 1}}}, kT0);
  const MatchedBy linked{{kManager, {2, 1, 0}}, {c.pp, {0, 1, 1}}};
  EXPECT_TRUE(became(c.d.saw_status(c.pg, c.gripper, linked, kT0), c.gripper, true));
  EXPECT_TRUE(c.d.judge(kT0 + 500ms).empty()) << "suspect";
  EXPECT_TRUE(became(c.d.judge(kT0 + 1000ms), c.gripper, false)) << "its statuses lapsed";
  // Meanwhile the player lost the gripper's participant.
  (void)c.d.saw_status(c.pp, c.player, MatchedBy{{kManager, {1, 1, 0}}}, kT0 + 1100ms);
  EXPECT_TRUE(c.d.saw_status(c.pg, c.gripper, linked, kT0 + 1200ms).empty())
      << "not back while the player cannot hear it";
  EXPECT_TRUE(became(c.d.saw_status(c.pp, c.player, MatchedBy{{kManager, {1, 1, 0}}, {c.pg, {0, 1, 1}}}, kT0 + 1300ms),
                     c.gripper, true));
}

// An agent kept out of service by a link that never comes says which, once
// it has waited a while (a normal start is not reported), and again only
// that much later.
TEST(AgentDirectory, AnAgentLongOutOfServiceSaysWhichLinkItLacks) {
  ColumnTwo c;
  (void)c.d.saw_status(c.pp, c.player, MatchedBy{{kManager, {1, 1, 0}}}, kT0);
  (void)c.d.saw_status(c.pg, c.gripper, MatchedBy{{kManager, {2, 1, 0}}, {c.pp, {0, 1, 1}}}, kT0);
  EXPECT_TRUE(c.d.overdue(kT0, 5s).empty());
  EXPECT_TRUE(c.d.overdue(kT0 + 4s, 5s).empty()) << "a start takes a while";
  // The player came first (no live peer to wait for) and is in service;
  // its status does not list the gripper yet.
  const auto told = c.d.overdue(kT0 + 5s, 5s);
  ASSERT_EQ(told.size(), 1u);
  EXPECT_EQ(
      told[0],
      "linear_element/2 is alive but not in service: the reports of player/6 do not reach it: the writer's end is "
      "not matched yet");
  EXPECT_TRUE(c.d.overdue(kT0 + 6s, 5s).empty()) << "not again at once";
  EXPECT_EQ(c.d.overdue(kT0 + 10s, 5s).size(), 1u);
}

}  // namespace
}  // namespace mhm::manager_dds
