#include "mhm/core/hint_book.hpp"

#include <gtest/gtest.h>

namespace mhm::core {
namespace {

TimeUs at(double s) { return from_seconds(s); }

HintsSpec spec() {
  HintsSpec s;
  s.horizon_s = 60.0;
  s.max_per_user_per_min = 3;
  return s;
}

Hint hint(const UserId& u, PostId post, DiscId d) { return Hint{u, post, d, 0}; }

TEST(HintBook, RefusesBadHintsWithTheirReasons) {
  HintBook book(spec(), 480, 30);
  const auto unknown_disc = book.admit(hint("ana", 0, 480), false, at(0));
  ASSERT_TRUE(unknown_disc);
  EXPECT_EQ(unknown_disc->code, RejectReason::UnknownDisc);
  EXPECT_NE(unknown_disc->reason.find("disc 480 is unknown"), std::string::npos) << unknown_disc->reason;
  const auto unknown_post = book.admit(hint("ana", 30, 1), false, at(0));
  ASSERT_TRUE(unknown_post);
  EXPECT_EQ(unknown_post->code, RejectReason::UnknownPost);
  const auto disqualified = book.admit(hint("greedy0", 1, 1), true, at(0));
  ASSERT_TRUE(disqualified);
  EXPECT_EQ(disqualified->code, RejectReason::UserDisqualified);
  EXPECT_NE(disqualified->reason.find("greedy0"), std::string::npos);
  const auto nameless = book.admit(hint("", 1, 1), false, at(0));
  ASSERT_TRUE(nameless);
  EXPECT_EQ(nameless->code, RejectReason::Malformed);
  EXPECT_EQ(book.counts().refused, 4u);
  EXPECT_EQ(book.counts().hints, 0u);
  EXPECT_TRUE(book.wanted(at(0)).empty());
}

TEST(HintBook, AFloodIsRefusedUntilTheMinuteHasPassed) {
  HintBook book(spec(), 480, 30);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(book.admit(hint("bob", 2, i), false, at(i)));
  const auto flood = book.admit(hint("bob", 2, 9), false, at(3));
  ASSERT_TRUE(flood);
  EXPECT_EQ(flood->code, RejectReason::TooManyRequests);
  EXPECT_NE(flood->reason.find("at most 3"), std::string::npos) << flood->reason;
  // Another user is not held back by bob's flood.
  EXPECT_FALSE(book.admit(hint("cy", 3, 7), false, at(3)));
  // A minute after bob's first hint, one more fits.
  EXPECT_FALSE(book.admit(hint("bob", 2, 9), false, at(60.5)));
}

TEST(HintBook, APersonLooksAtOnePageAtATime) {
  HintBook book(spec(), 480, 30);
  ASSERT_FALSE(book.admit(hint("ana", 0, 10), false, at(0)));
  ASSERT_FALSE(book.admit(hint("ana", 0, 11), false, at(1)));  // the next page
  ASSERT_FALSE(book.admit(hint("bob", 1, 20), false, at(2)));
  ASSERT_FALSE(book.admit(hint("bob", 4, 21), false, at(3)));  // moved to another post
  const auto w = book.wanted(at(3));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].disc, 21);  // newest first
  EXPECT_EQ(w[1].disc, 11);
  EXPECT_EQ(book.live(), 2u);
  EXPECT_FALSE(book.hinted(10, at(3)));
}

TEST(HintBook, NeverHoldsMoreLiveHintsThanPosts) {
  HintBook book(spec(), 480, 2);
  ASSERT_FALSE(book.admit(hint("ana", 0, 10), false, at(0)));
  ASSERT_FALSE(book.admit(hint("bob", 1, 11), false, at(1)));
  ASSERT_FALSE(book.admit(hint("cy", 1, 12), false, at(2)));
  EXPECT_EQ(book.live(), 2u);
  EXPECT_FALSE(book.hinted(10, at(2))) << "the oldest hint is dropped";
  EXPECT_TRUE(book.hinted(12, at(2)));
}

TEST(HintBook, AHintPastTheHorizonIsWrongAndItsDiscUnwanted) {
  HintBook book(spec(), 480, 30);
  ASSERT_FALSE(book.admit(hint("ana", 0, 10), false, at(0)));
  book.fetching(Prefetch{10, 7, 3, at(0)});
  EXPECT_TRUE(book.wanted(at(1)).empty()) << "a disc already fetched is not wanted twice";
  EXPECT_TRUE(book.unwanted(at(59)).empty());
  const auto gone = book.unwanted(at(61));
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].disc, 10);
  book.sent_home(10);
  EXPECT_EQ(book.counts().prefetches_wasted, 1u);
  EXPECT_FALSE(book.holds(10));
}

TEST(HintBook, ARequestUsesUpItsHintAndTakesOverThePrefetch) {
  HintBook book(spec(), 480, 30);
  ASSERT_FALSE(book.admit(hint("ana", 0, 10), false, at(0)));
  book.fetching(Prefetch{10, 7, 3, at(0)});
  const auto taken = book.on_request(10, at(20));
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->player, 3);
  EXPECT_EQ(book.counts().hint_hits, 1u);
  EXPECT_EQ(book.counts().prefetch_hits, 1u);
  EXPECT_FALSE(book.holds(10));
  EXPECT_EQ(book.live(), 0u);
  // A request for a disc nobody hinted is no hit.
  EXPECT_FALSE(book.on_request(11, at(21)));
  EXPECT_EQ(book.counts().hint_hits, 1u);
}

TEST(HintBook, AFetchCalledOffBeforeTheDiscMovedIsNoWaste) {
  HintBook book(spec(), 480, 30);
  ASSERT_FALSE(book.admit(hint("ana", 0, 10), false, at(0)));
  book.fetching(Prefetch{10, 7, 3, at(0)});
  book.called_off(10, false);
  EXPECT_EQ(book.counts().prefetches_yielded, 1u);
  EXPECT_EQ(book.counts().prefetches_wasted, 0u);
  ASSERT_FALSE(book.admit(hint("bob", 1, 12), false, at(1)));
  book.fetching(Prefetch{12, 8, 4, at(1)});
  book.called_off(12, true);
  EXPECT_EQ(book.counts().prefetches_wasted, 1u);
}

}  // namespace
}  // namespace mhm::core
