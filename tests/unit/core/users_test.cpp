#include "mhm/core/users.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace mhm::core {
namespace {

UsersSpec spec() {
  UsersSpec s;
  s.default_priority = 1.0;
  s.max_active_requests = 2;
  s.max_requests_per_window = 10;
  s.window_s = 600.0;
  s.disqualify_s = 900.0;
  return s;
}

TimeUs at(double s) { return from_seconds(s); }

// One accepted request that ends at once: counts in the window, not as active.
void served(UserRegistry& users, const UserId& u, TimeUs now) {
  ASSERT_FALSE(users.admit(u, now)) << "attempt at " << to_seconds(now) << " s";
  users.on_accepted(u, now);
  users.on_ended(u);
}

TEST(UserRegistry, AdmitsWithinTheLimits) {
  UserRegistry users(spec());
  EXPECT_FALSE(users.admit("ana", at(0)));
  users.on_accepted("ana", at(0));
  EXPECT_EQ(users.active("ana"), 1);
  EXPECT_FALSE(users.admit("ana", at(1)));
  users.on_accepted("ana", at(1));
  EXPECT_EQ(users.active("ana"), 2);
  users.on_ended("ana");
  EXPECT_EQ(users.active("ana"), 1);
  EXPECT_FALSE(users.disqualified("ana", at(2)));
  EXPECT_EQ(users.disqualified_until("ana"), 0);
  EXPECT_EQ(users.active("nobody"), 0);
}

TEST(UserRegistry, TooManyActiveRequestsDisqualifies) {
  UserRegistry users(spec());
  for (int k = 0; k < 2; ++k) {
    ASSERT_FALSE(users.admit("bo", at(k)));
    users.on_accepted("bo", at(k));
  }
  const auto r = users.admit("bo", at(5));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, RejectReason::TooManyRequests);
  EXPECT_EQ(r->reason, "user bo is disqualified for 900 s: 3 active requests asked, limit 2");
  EXPECT_TRUE(users.disqualified("bo", at(5)));
  EXPECT_EQ(users.disqualified_until("bo"), at(905));
}

TEST(UserRegistry, TooManyRequestsInTheWindowDisqualifies) {
  UserRegistry users(spec());
  for (int k = 0; k < 10; ++k) served(users, "cy", at(10.0 * k));
  const auto r = users.admit("cy", at(100));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, RejectReason::TooManyRequests);
  EXPECT_EQ(r->reason, "user cy is disqualified for 900 s: 11 requests in 600 s, limit 10");
}

TEST(UserRegistry, DisqualifiedUserIsRefusedUntilItExpires) {
  UserRegistry users(spec());
  for (int k = 0; k < 10; ++k) served(users, "di", at(k));
  ASSERT_TRUE(users.admit("di", at(10)));  // disqualified until 910 s
  const auto r = users.admit("di", at(500.5));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, RejectReason::UserDisqualified);
  EXPECT_EQ(r->reason,
            "user di is disqualified for another 409.5 s: 11 requests in 600 s, "
            "limit 10");
  EXPECT_TRUE(users.disqualified("di", at(909.9)));
  EXPECT_FALSE(users.disqualified("di", at(910)));
  // Refusals while disqualified do not prolong it, and afterwards the user starts afresh.
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(users.admit("di", at(600 + k)));
  EXPECT_EQ(users.disqualified_until("di"), at(910));
  for (int k = 0; k < 10; ++k) served(users, "di", at(910 + k));
  EXPECT_FALSE(users.disqualified("di", at(920)));
}

TEST(UserRegistry, WindowSlides) {
  UserRegistry users(spec());
  for (int k = 0; k < 10; ++k) served(users, "ed", at(60.0 * k));  // 0 .. 540 s
  // At 600 s the attempt of 0 s has left the window: 10 in the window, fine.
  served(users, "ed", at(600));
  // At 659 s the attempt of 60 s is still in: 11 in the window.
  const auto r = users.admit("ed", at(659));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, RejectReason::TooManyRequests);
}

TEST(UserRegistry, SteadyRateBelowTheLimitIsNeverRefused) {
  UserRegistry users(spec());
  for (int k = 0; k < 1000; ++k) served(users, "fay", at(61.0 * k));
  EXPECT_FALSE(users.disqualified("fay", at(61'000)));
}

TEST(UserRegistry, Priority) {
  UserRegistry users(spec());
  EXPECT_DOUBLE_EQ(users.priority("gus"), 1.0);
  const auto ok = users.set_priority("gus", 0.5);
  ASSERT_TRUE(std::holds_alternative<double>(ok));
  EXPECT_DOUBLE_EQ(users.priority("gus"), 0.5);
  EXPECT_TRUE(std::holds_alternative<double>(users.set_priority("gus", 100.0)));
  for (double bad : {0.0, -1.0, 100.5, std::nan(""), HUGE_VAL}) {
    const auto r = users.set_priority("gus", bad);
    ASSERT_TRUE(std::holds_alternative<Rejection>(r)) << bad;
    EXPECT_EQ(std::get<Rejection>(r).code, RejectReason::BadPriority);
    EXPECT_NE(std::get<Rejection>(r).reason.find("must be > 0 and <= 100"), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(users.priority("gus"), 100.0);  // a refusal changes nothing
  const auto r = users.set_priority("hal", -2);
  EXPECT_EQ(std::get<Rejection>(r).reason, "priority factor for user hal must be > 0 and <= 100, got -2");
}

TEST(UserRegistry, MemoryStaysBoundedUnderAFloodOfUsers) {
  UserRegistry users(spec());
  // 100k distinct users, one request each, 20 per second: each user's request
  // ends at once and leaves the window after 600 s.
  for (int k = 0; k < 100'000; ++k) {
    const UserId u = "flood-" + std::to_string(k);
    served(users, u, at(0.05 * k));
  }
  // Live users: those of the last window (12k at 20/s); at most twice that.
  EXPECT_LE(users.size(), 2u * 12'001u + 1u);
  EXPECT_GE(users.size(), 12'000u);
}

TEST(UserRegistry, NothingThatMattersIsForgotten) {
  UserRegistry users(spec());
  ASSERT_FALSE(users.admit("active", at(0)));
  users.on_accepted("active", at(0));
  ASSERT_TRUE(std::holds_alternative<double>(users.set_priority("vip", 0.25)));
  for (int k = 0; k < 50'000; ++k) {
    if (k == 45'000)
      for (int n = 0; n < 11; ++n) (void)users.admit("banned", at(4500));  // until 5400 s
    served(users, "u" + std::to_string(k), at(0.1 * k));
  }
  EXPECT_LE(users.size(), 2u * 6'004u + 1u);  // 6000 users in the last window, and these three
  EXPECT_EQ(users.active("active"), 1);
  EXPECT_DOUBLE_EQ(users.priority("vip"), 0.25);
  EXPECT_TRUE(users.disqualified("banned", at(5000)));
}

TEST(UserRegistry, RecordsRestore) {
  UserRegistry a(spec());
  ASSERT_FALSE(a.admit("ivy", at(0)));
  a.on_accepted("ivy", at(0));
  ASSERT_TRUE(std::holds_alternative<double>(a.set_priority("ivy", 2.0)));
  for (int k = 0; k < 11; ++k) (void)a.admit("jo", at(k));
  UserRegistry b(spec());
  b.restore(a.records());
  EXPECT_EQ(b.active("ivy"), 1);
  EXPECT_DOUBLE_EQ(b.priority("ivy"), 2.0);
  EXPECT_EQ(b.disqualified_until("jo"), a.disqualified_until("jo"));
  const auto r = b.admit("jo", at(20));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, RejectReason::UserDisqualified);
  EXPECT_EQ(b.records().size(), a.records().size());
}

}  // namespace
}  // namespace mhm::core
