// Browsing hints against the fake plant: a hinted disc is fetched ahead and
// its request takes it over; speculative work never delays a real request
// beyond the one device action already under way; a wrong hint's disc goes
// home in idle time; bad hints are refused with their reasons.

#include <gtest/gtest.h>

#include <algorithm>

#include "fake_plant.hpp"

namespace mhm::testing {
namespace {

TimeUs secs(double s) { return from_seconds(s); }

struct Rig {
  explicit Rig(PlantConfig c = small_config()) : cfg(c), timing(cfg), plant(cfg), manager(cfg, plant, 0) {
    plant.attach(manager);
  }
  RequestId play(const std::string& user, PostId post, DiscId disc) {
    return accepted(manager.play({user, post, disc}, plant.now()));
  }
  Result<std::string> hint(const std::string& user, PostId post, DiscId disc) {
    return manager.hint(Hint{user, post, disc, plant.now()}, plant.now());
  }
  // Waiting time of a request that plays by `within` from now.
  double wait_s(RequestId id, double within_s) {
    plant.advance(secs(within_s));
    const RequestStatus* s = manager.request(id);
    EXPECT_EQ(s->state, RequestState::Playing);
    return to_seconds(s->playing_at - s->accepted_at);
  }
  int picks_of(DiscId d) const {
    return static_cast<int>(std::count_if(plant.sent().begin(), plant.sent().end(),
                                          [&](const Action& a) { return a.kind == ActionKind::Pick && a.disc == d; }));
  }
  PlantConfig cfg;
  TimingModel timing;
  FakePlant plant;
  Manager manager;
};

// Disc d starts in column d % 5 at level d / 5 (the factory layout).
DiscId disc_in(int column, int level) { return level * 5 + column; }

bool refused(const Result<std::string>& r) { return std::holds_alternative<Rejection>(r); }
// The rejection of a hint that must be refused.
Rejection rejection(const Result<std::string>& r) {
  if (!refused(r)) {
    ADD_FAILURE() << "accepted: " << std::get<std::string>(r);
    return {};
  }
  return std::get<Rejection>(r);
}

TEST(Hints, AHintedDiscIsFetchedAheadAndItsRequestTakesItOver) {
  const DiscId d = disc_in(2, 40);
  Rig plain;
  const double unhinted = plain.wait_s(plain.play("ana", 4, d), 30);

  Rig r;
  const auto answer = r.hint("ana", 4, d);
  ASSERT_FALSE(refused(answer));
  EXPECT_NE(std::get<std::string>(answer).find("fetched ahead to player"), std::string::npos)
      << std::get<std::string>(answer);
  r.plant.advance(secs(20));
  const Place w = r.plant.truth().where(d);
  ASSERT_EQ(w.kind, PlaceKind::Player);
  EXPECT_EQ(r.cfg.column_of_player(w.index), 2);
  EXPECT_EQ(r.plant.truth().player_mode(w.index), PlayerMode::Loaded) << "loaded and paused";
  EXPECT_EQ(r.plant.truth().post_player(4), -1) << "nobody hears it before pressing play";

  const RequestId id = r.play("ana", 4, d);
  const double hinted = r.wait_s(id, 5);
  EXPECT_LE(hinted, to_seconds(r.timing.connect()) + 1e-6) << "only the post is left to connect";
  EXPECT_GT(unhinted, 5.0);
  EXPECT_EQ(r.manager.request(id)->player, w.index);
  EXPECT_EQ(r.manager.hint_counts().prefetch_hits, 1u);
  EXPECT_EQ(r.manager.hint_counts().hint_hits, 1u);

  accepted(r.manager.stop("ana", r.plant.now()));
  r.plant.run_all();
  EXPECT_EQ(r.plant.truth().where(d).kind, PlaceKind::Shelf);
  EXPECT_EQ(r.manager.hint_counts().prefetches_wasted, 0u);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
  EXPECT_EQ(r.manager.current_state(), r.plant.truth());
}

// A hint for disc A and a request for disc B of the same column race: the
// request arrives as the fetch of A begins, or while its first move is
// under way. The fetch is called off: B waits for the move already under
// way (a device action, once begun, runs to its end) and for nothing else.
TEST(Hints, SpeculativeWorkNeverDelaysARealRequest) {
  const DiscId a = disc_in(1, 80);
  const DiscId b = disc_in(1, 10);
  for (const double lag_s : {0.0, 0.5}) {
    SCOPED_TRACE("request " + std::to_string(lag_s) + " s after the hint");
    Rig plain;
    plain.plant.advance(secs(lag_s));
    const double unhinted = plain.wait_s(plain.play("bob", 1, b), 30);

    Rig r;
    const int start = r.plant.truth().gripper_level(1);
    ASSERT_FALSE(refused(r.hint("ana", 0, a)));
    r.plant.advance(secs(lag_s));
    const RequestId id = r.play("bob", 1, b);
    const double hinted = r.wait_s(id, 30);

    const double move_to_a = to_seconds(r.timing.move(start, a / 5));
    const double under_way = move_to_a - lag_s;
    ASSERT_GT(under_way, 0.0) << "the request must come while the move is under way";
    const double detour = to_seconds(r.timing.move(a / 5, b / 5)) - to_seconds(r.timing.move(start, b / 5));
    EXPECT_NEAR(hinted, unhinted + under_way + detour, 1e-3)
        << "the request waits for the move under way, and for nothing else of the fetch";
    // A stayed on its shelf until the gripper had put B on its player (the
    // hint, still live, may fetch it once the gripper is free again).
    const auto& sent = r.plant.sent();
    const auto first = [&](ActionKind k, DiscId d) {
      return std::find_if(sent.begin(), sent.end(), [&](const Action& x) { return x.kind == k && x.disc == d; });
    };
    ASSERT_NE(first(ActionKind::Place, b), sent.end());
    EXPECT_GT(first(ActionKind::Pick, a), first(ActionKind::Place, b))
        << "the fetch stopped before its disc left the shelf";
    EXPECT_EQ(r.manager.hint_counts().prefetches_yielded, 1u);
    EXPECT_EQ(r.manager.hint_counts().prefetches_wasted, 0u);
    EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
  }
}

TEST(Hints, ARequestTakesOverAFetchInFlight) {
  const DiscId d = disc_in(3, 60);
  Rig plain;
  const double unhinted = plain.wait_s(plain.play("ana", 2, d), 30);

  Rig r;
  ASSERT_FALSE(refused(r.hint("ana", 2, d)));
  r.plant.advance(secs(2.5));  // the disc is being picked or carried
  ASSERT_NE(r.plant.truth().where(d).kind, PlaceKind::Player);
  const RequestId id = r.play("ana", 2, d);
  EXPECT_EQ(r.manager.request(id)->state, RequestState::Executing) << "no new plan: it goes on";
  const double hinted = r.wait_s(id, 30);
  EXPECT_NEAR(hinted + 2.5, unhinted, 1e-3) << "the fetch was its delivery, begun 2.5 s earlier";
  EXPECT_EQ(r.picks_of(d), 1);
  EXPECT_EQ(r.manager.hint_counts().prefetch_hits, 1u);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
}

TEST(Hints, AWrongHintsDiscGoesHomeInIdleTime) {
  Rig r;
  const DiscId d = disc_in(0, 30);
  ASSERT_FALSE(refused(r.hint("ana", 0, d)));
  r.plant.advance(secs(20));
  const Place parked = r.plant.truth().where(d);
  ASSERT_EQ(parked.kind, PlaceKind::Player);
  // Nobody asks for it: past the hint's horizon it goes back to a shelf.
  r.plant.advance(secs(r.cfg.hints.horizon_s));
  r.plant.run_all();
  EXPECT_EQ(r.plant.truth().where(d).kind, PlaceKind::Shelf);
  EXPECT_EQ(r.plant.truth().where(d).column, 0);
  EXPECT_EQ(r.plant.truth().player_mode(parked.index), PlayerMode::Empty);
  EXPECT_EQ(r.manager.hint_counts().prefetches_wasted, 1u);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
  EXPECT_EQ(r.manager.current_state(), r.plant.truth());
  // A later request for it is served as usual.
  const RequestId id = r.play("bob", 1, d);
  r.wait_s(id, 30);
}

TEST(Hints, BadHintsAreRefusedWithTheirReasons) {
  PlantConfig cfg = small_config();
  cfg.users.max_requests_per_window = 3;
  cfg.users.window_s = 60;
  Rig r(cfg);
  const Rejection unknown = rejection(r.hint("ana", 0, 480));
  EXPECT_EQ(unknown.code, RejectReason::UnknownDisc);
  EXPECT_NE(unknown.reason.find("disc 480 is unknown"), std::string::npos) << unknown.reason;
  const Rejection no_post = rejection(r.hint("ana", 30, 1));
  EXPECT_EQ(no_post.code, RejectReason::UnknownPost);

  for (int i = 0; i < 3; ++i) accepted(r.manager.cancel(r.play("greedy", i, disc_in(4, i)), r.plant.now()));
  ASSERT_TRUE(std::holds_alternative<Rejection>(r.manager.play({"greedy", 5, disc_in(4, 9)}, r.plant.now())));
  const Rejection disqualified = rejection(r.hint("greedy", 5, disc_in(2, 2)));
  EXPECT_EQ(disqualified.code, RejectReason::UserDisqualified);
  EXPECT_NE(disqualified.reason.find("greedy"), std::string::npos);
  r.plant.run_all();
  EXPECT_EQ(r.picks_of(disc_in(2, 2)), 0) << "a refused hint moves nothing";

  // A flood: more hints in a minute than the plant allows.
  for (int i = 0; i < r.cfg.hints.max_per_user_per_min; ++i) ASSERT_FALSE(refused(r.hint("cy", 7, disc_in(3, i))));
  const Rejection flood = rejection(r.hint("cy", 7, disc_in(3, 50)));
  EXPECT_EQ(flood.code, RejectReason::TooManyRequests);
  EXPECT_NE(flood.reason.find("in the last minute"), std::string::npos) << flood.reason;
  EXPECT_EQ(r.manager.hint_counts().refused, 4u);
}

TEST(Hints, AreIgnoredWhileTheColumnServesARequest) {
  Rig r;
  const DiscId busy = disc_in(3, 20);
  const DiscId hinted = disc_in(3, 70);
  const RequestId id = r.play("ana", 0, busy);
  const auto answer = r.hint("bob", 1, hinted);
  ASSERT_FALSE(refused(answer));
  EXPECT_NE(std::get<std::string>(answer).find("not fetched ahead"), std::string::npos)
      << std::get<std::string>(answer);
  r.wait_s(id, 30);
  EXPECT_EQ(r.plant.truth().where(hinted).kind, PlaceKind::Player) << "fetched once the column is idle";
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
}

}  // namespace
}  // namespace mhm::testing
