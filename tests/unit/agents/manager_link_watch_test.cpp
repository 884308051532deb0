// ManagerLinkWatch without DDS: an agent whose manager reads it but no
// longer writes to it joins again; so does one the manager no longer hears
// (its snapshots list the agent as lost, or stop) while the agent hears it.
#include "mhm/agents/manager_link_watch.hpp"

#include <gtest/gtest.h>

namespace mhm::agents {
namespace {

using namespace std::chrono_literals;

wire::Participant participant(unsigned char id) {
  wire::Participant p;
  p.value[0] = id;
  return p;
}

class ManagerLinkWatchTest : public ::testing::Test {
 protected:
  ManagerLinkWatch watch{3s};
  ManagerLinkWatch::Clock::time_point t0{ManagerLinkWatch::Clock::now()};
  wire::Participant manager{participant(1)};
  wire::Participant peer{participant(2)};
};

TEST_F(ManagerLinkWatchTest, AWholeLinkIsNoReason) {
  wire::MatchedBy m{{manager, {2, 1, 0}}, {peer, {0, 1, 1}}};
  EXPECT_FALSE(watch.check(m, t0));
  EXPECT_FALSE(watch.check(m, t0 + 60s));
}

TEST_F(ManagerLinkWatchTest, APeerReadingUsIsNoManager) {
  EXPECT_FALSE(watch.check({{peer, {0, 1, 0}}}, t0));
  EXPECT_FALSE(watch.check({{peer, {0, 1, 0}}}, t0 + 60s));
}

TEST_F(ManagerLinkWatchTest, AManagerReadingUsWhoseWritersStayUnmatchedIsOneReason) {
  watch.check({{manager, {2, 1, 0}}}, t0);
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 1s));
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 3s));
  const auto why = watch.check({{manager, {0, 1, 0}}}, t0 + 4s);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("have not matched us for 3000 ms"), std::string::npos) << *why;
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 10s));  // once: it forgot the manager
}

TEST_F(ManagerLinkWatchTest, WritersMatchedAgainInTimeAreNoReason) {
  watch.check({{manager, {2, 1, 0}}}, t0);
  watch.check({{manager, {0, 1, 0}}}, t0 + 1s);
  watch.check({{manager, {2, 1, 0}}}, t0 + 2s);
  EXPECT_FALSE(watch.check({{manager, {2, 1, 0}}}, t0 + 10s));
}

TEST_F(ManagerLinkWatchTest, AManagerGoneAltogetherIsNoReason) {
  watch.check({{manager, {2, 1, 0}}}, t0);
  watch.check({{manager, {0, 1, 0}}}, t0 + 1s);
  watch.check({}, t0 + 2s);  // killed: every endpoint gone at its lease
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 10s));
}

TEST_F(ManagerLinkWatchTest, ANewParticipantOfOursStartsAfresh) {
  watch.check({{manager, {2, 1, 0}}}, t0);
  watch.reset();
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 1s));
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 10s));
}

// A link lost one way toward the manager: we see it matched both ways.
TEST_F(ManagerLinkWatchTest, ListedAsLostWhileLinkedIsOneReasonAfterTheBound) {
  const wire::MatchedBy linked{{manager, {2, 1, 0}}};
  watch.snapshot(false, t0);
  EXPECT_FALSE(watch.check(linked, t0));
  watch.snapshot(true, t0 + 1s);
  EXPECT_FALSE(watch.check(linked, t0 + 1s));
  watch.snapshot(true, t0 + 6s);
  EXPECT_FALSE(watch.check(linked, t0 + 6s));
  const auto why = watch.check(linked, t0 + 7s);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("listed us as lost for 6000 ms"), std::string::npos) << *why;
  EXPECT_FALSE(watch.check(linked, t0 + 8s));  // once: the new participant starts afresh
}

// A short loss one way mends by itself: the manager hears us again in time.
TEST_F(ManagerLinkWatchTest, LostForLessThanTheBoundIsNoReason) {
  const wire::MatchedBy linked{{manager, {2, 1, 0}}};
  watch.check(linked, t0);
  watch.snapshot(true, t0 + 1s);
  for (auto t = t0 + 5s; t <= t0 + 30s; t += 1s) {
    watch.snapshot(false, t);
    EXPECT_FALSE(watch.check(linked, t));
  }
}

// Listed as lost while our own links do not match: we are starting or
// restarting, and the manager waits for those links, not for our hearing.
TEST_F(ManagerLinkWatchTest, ListedAsLostWhileNotLinkedIsNoReason) {
  watch.snapshot(true, t0);
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0));
  EXPECT_FALSE(watch.check({{manager, {0, 1, 0}}}, t0 + 30s));
  // Linked now: the bound counts from then.
  EXPECT_FALSE(watch.check({{manager, {2, 1, 0}}}, t0 + 31s));
  EXPECT_FALSE(watch.check({{manager, {2, 1, 0}}}, t0 + 36s));
  EXPECT_TRUE(watch.check({{manager, {2, 1, 0}}}, t0 + 37s));
}

// The manager dropped us and writes us nothing, while our links look matched.
TEST_F(ManagerLinkWatchTest, SnapshotsStoppedWhileLinkedIsOneReasonPastTheLease) {
  const wire::MatchedBy linked{{manager, {2, 1, 0}}};
  watch.check(linked, t0);
  watch.snapshot(false, t0 + 1s);
  EXPECT_FALSE(watch.check(linked, t0 + 15s));
  const auto why = watch.check(linked, t0 + 16s);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("no plant snapshot from the manager for 15000 ms"), std::string::npos) << *why;
}

// A killed manager is unmatched at its participant lease, before the bound.
TEST_F(ManagerLinkWatchTest, AManagerKilledIsNoReasonForSilence) {
  watch.check({{manager, {2, 1, 0}}}, t0);
  watch.snapshot(false, t0);
  watch.check({{manager, {2, 1, 0}}}, t0 + 9s);
  EXPECT_FALSE(watch.check({}, t0 + 10s));
  EXPECT_FALSE(watch.check({}, t0 + 60s));
}

// A stand-in manager (tests) writes commands and no snapshots: no silence.
TEST_F(ManagerLinkWatchTest, NoSnapshotEverHeardIsNoReason) {
  watch.check({{manager, {2, 1, 0}}}, t0);
  EXPECT_FALSE(watch.check({{manager, {2, 1, 0}}}, t0 + 120s));
}

// A link that stays one-sided: each join waits twice as long as the one
// before, until the manager hears us again.
TEST_F(ManagerLinkWatchTest, JoinsThatDoNotMendWaitLongerEachTime) {
  const wire::MatchedBy linked{{manager, {2, 1, 0}}};
  auto t = t0;
  watch.check(linked, t);
  watch.snapshot(true, t);
  t += 6s;
  ASSERT_TRUE(watch.check(linked, t));  // the first join after 6 s
  watch.check(linked, t);
  watch.snapshot(true, t);
  EXPECT_FALSE(watch.check(linked, t + 11s));
  t += 12s;
  ASSERT_TRUE(watch.check(linked, t));  // the second after 12 s
  watch.check(linked, t);
  watch.snapshot(true, t);
  EXPECT_FALSE(watch.check(linked, t + 23s));
  t += 24s;
  ASSERT_TRUE(watch.check(linked, t));
  // Heard again: the next loss waits the first bound again.
  watch.check(linked, t);
  watch.snapshot(false, t);
  watch.snapshot(true, t + 1s);
  EXPECT_TRUE(watch.check(linked, t + 7s));
}

}  // namespace
}  // namespace mhm::agents
