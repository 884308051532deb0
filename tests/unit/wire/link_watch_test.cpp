// LinkWatch without DDS: when a process joins the domain again because a
// link went one-sided.
#include "mhm/wire/link_watch.hpp"

#include <gtest/gtest.h>

namespace mhm::wire {
namespace {

TEST(LinkWatch, NothingHappenedIsNoReason) {
  LinkWatch w;
  w.discovered("01.02");
  EXPECT_FALSE(w.take_reason());
}

TEST(LinkWatch, AParticipantHeardAgainAfterItsLeaseRanOutIsOneReason) {
  LinkWatch w;
  w.discovered("01.02");
  w.dropped("01.02", "mhm_manager");
  EXPECT_FALSE(w.take_reason());  // not before it is heard again
  w.discovered("01.02");
  const auto why = w.take_reason();
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("heard again mhm_manager"), std::string::npos) << *why;
  EXPECT_FALSE(w.take_reason());  // once
  w.discovered("01.02");
  EXPECT_FALSE(w.take_reason());
}

TEST(LinkWatch, ACleanLeaveOrARestartIsNoReason) {
  LinkWatch w;
  w.dropped("01.02", "player/3");
  w.left("01.02");
  w.discovered("01.02");
  w.discovered("01.03");  // a restarted process is a new participant
  EXPECT_FALSE(w.take_reason());
}

TEST(LinkWatch, ManyBackAtOnceGiveOneReason) {
  LinkWatch w;
  w.dropped("01", "player/1");
  w.dropped("02", "player/2");
  w.discovered("01");
  w.discovered("02");
  ASSERT_TRUE(w.take_reason());
  EXPECT_FALSE(w.take_reason());
}

TEST(LinkWatch, ANewParticipantOfOursForgetsWhatTheOldOneDropped) {
  LinkWatch w;
  w.dropped("01", "player/1");
  w.reset();
  w.discovered("01");
  EXPECT_FALSE(w.take_reason());
}

}  // namespace
}  // namespace mhm::wire
