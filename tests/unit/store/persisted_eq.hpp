#pragma once
// Field-by-field comparison of PersistedState, with messages that say which
// part differs.

#include <gtest/gtest.h>

#include "mhm/core/manager.hpp"

namespace mhm::testing {

inline void expect_same_request(const core::RequestStatus& a, const core::RequestStatus& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.user, b.user) << "request " << a.id;
  EXPECT_EQ(a.post, b.post) << "request " << a.id;
  EXPECT_EQ(a.disc, b.disc) << "request " << a.id;
  EXPECT_EQ(a.state, b.state) << "request " << a.id;
  EXPECT_EQ(a.reason, b.reason) << "request " << a.id;
  EXPECT_EQ(a.player, b.player) << "request " << a.id;
  EXPECT_EQ(a.accepted_at, b.accepted_at) << "request " << a.id;
  EXPECT_EQ(a.playing_at, b.playing_at) << "request " << a.id;
  EXPECT_EQ(a.changed_at, b.changed_at) << "request " << a.id;
}

inline void expect_same_user(const core::UserRecord& a, const core::UserRecord& b) {
  EXPECT_EQ(a.user, b.user);
  EXPECT_EQ(a.active, b.active) << a.user;
  EXPECT_EQ(a.priority, b.priority) << a.user;
  EXPECT_EQ(a.disqualified_until, b.disqualified_until) << a.user;
  EXPECT_EQ(a.disqualified_because, b.disqualified_because) << a.user;
  EXPECT_EQ(a.attempts, b.attempts) << a.user;
}

inline void expect_same(const core::PersistedState& a, const core::PersistedState& b) {
  EXPECT_TRUE(a.plant == b.plant) << "plant states differ";
  for (core::DiscId d = 0; d < a.plant.discs() && d < b.plant.discs(); ++d)
    EXPECT_EQ(a.plant.where(d), b.plant.where(d)) << "disc " << d;
  ASSERT_EQ(a.requests.size(), b.requests.size());
  for (std::size_t i = 0; i < a.requests.size(); ++i) expect_same_request(a.requests[i], b.requests[i]);
  auto by_name = [](std::vector<core::UserRecord> v) {
    std::sort(v.begin(), v.end(), [](const auto& x, const auto& y) { return x.user < y.user; });
    return v;
  };
  const auto ua = by_name(a.users);
  const auto ub = by_name(b.users);
  ASSERT_EQ(ua.size(), ub.size());
  for (std::size_t i = 0; i < ua.size(); ++i) expect_same_user(ua[i], ub[i]);
  EXPECT_EQ(a.statistics, b.statistics);
  EXPECT_EQ(a.statistics_reference, b.statistics_reference);
  EXPECT_EQ(a.next_request, b.next_request);
  EXPECT_EQ(a.uncertain, b.uncertain);
}

}  // namespace mhm::testing
