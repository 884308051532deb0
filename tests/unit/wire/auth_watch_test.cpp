// AuthWatch without DDS: when a secured process joins the domain again
// because a peer it discovered never authenticated.
#include "mhm/wire/auth_watch.hpp"

#include <gtest/gtest.h>

namespace mhm::wire {
namespace {

using namespace std::chrono_literals;
using Clock = AuthWatch::Clock;

TEST(AuthWatch, APeerThatAuthenticatesWithinTheBoundIsNoReason) {
  AuthWatch w(20s);
  const auto t0 = Clock::now();
  w.discovered("01.02", "player/3", t0);
  EXPECT_FALSE(w.overdue(t0 + 19s));
  w.authorized("01.02");
  EXPECT_FALSE(w.overdue(t0 + 60s));
  w.discovered("01.02", "player/3", t0 + 61s);  // its announcements go on
  EXPECT_FALSE(w.overdue(t0 + 120s));
}

TEST(AuthWatch, APeerDiscoveredAndNeverAuthenticatedIsOneReasonNamingIt) {
  AuthWatch w(20s);
  const auto t0 = Clock::now();
  w.discovered("01.02", "linear_element/4", t0);
  const auto why = w.overdue(t0 + 21s);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("participant linear_element/4 discovered 21 s ago never authenticated"), std::string::npos)
      << *why;
  EXPECT_FALSE(w.overdue(t0 + 22s)) << "once";
}

TEST(AuthWatch, ARefusedPeerIsNeverAReason) {
  AuthWatch w(20s);
  const auto t0 = Clock::now();
  w.discovered("01.02", "intruder", t0);
  w.refused("01.02");
  w.discovered("01.02", "intruder", t0 + 1s);
  EXPECT_FALSE(w.overdue(t0 + 60s)) << "an intruder must not make the plant join again";
}

TEST(AuthWatch, APeerGoneBeforeTheBoundIsNoReasonAndStartsAnewWhenSeenAgain) {
  AuthWatch w(20s);
  const auto t0 = Clock::now();
  w.discovered("01.02", "carousel", t0);
  w.gone("01.02");
  EXPECT_FALSE(w.overdue(t0 + 30s));
  w.discovered("01.02", "carousel", t0 + 30s);
  EXPECT_FALSE(w.overdue(t0 + 49s));
  EXPECT_TRUE(w.overdue(t0 + 51s));
}

}  // namespace
}  // namespace mhm::wire
