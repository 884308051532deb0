// ManagerLinkWatch without DDS: an agent whose manager reads it but no
// longer writes to it joins again.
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

}  // namespace
}  // namespace mhm::agents
