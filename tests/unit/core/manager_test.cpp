// The manager against the fake plant: requests are served end to end, the
// net's invariants hold, the three views agree, rejections say why.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "fake_plant.hpp"
#include "mhm/core/fault_response.hpp"

namespace mhm::testing {
namespace {

TimeUs secs(double s) { return from_seconds(s); }

struct Rig {
  explicit Rig(PlantConfig c = small_config()) : cfg(c), plant(cfg), manager(cfg, plant, 0) { plant.attach(manager); }
  RequestId play(const std::string& user, PostId post, DiscId disc) {
    return accepted(manager.play({user, post, disc}, plant.now()));
  }
  RequestState state(RequestId id) const { return manager.request(id)->state; }
  PlantConfig cfg;
  FakePlant plant;
  Manager manager;
};

// Disc d starts in column d % 5 at level d / 5 (the factory layout).
DiscId disc_in(int column, int level) { return level * 5 + column; }

TEST(Manager, ServesAPlayEndToEndAndReturnsTheDisc) {
  Rig r;
  const DiscId d = disc_in(2, 10);
  const RequestId id = r.play("ana", 4, d);
  r.plant.run_all();
  ASSERT_EQ(r.state(id), RequestState::Playing);
  const RequestStatus* st = r.manager.request(id);
  ASSERT_GE(st->player, 0);
  EXPECT_EQ(r.cfg.column_of_player(st->player), 2);
  EXPECT_EQ(r.plant.truth().player_disc(st->player), d);
  EXPECT_EQ(r.plant.truth().player_mode(st->player), PlayerMode::Playing);
  EXPECT_EQ(r.plant.truth().post_player(4), st->player);
  EXPECT_GT(st->playing_at, 0);

  accepted(r.manager.stop("ana", r.plant.now()));
  EXPECT_EQ(r.state(id), RequestState::Done);
  r.plant.run_all();
  EXPECT_EQ(r.plant.truth().where(d).kind, PlaceKind::Shelf);
  EXPECT_EQ(r.plant.truth().where(d).column, 2);
  EXPECT_EQ(r.plant.truth().player_mode(st->player), PlayerMode::Empty);
  EXPECT_EQ(r.plant.truth().post_player(4), -1);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
  EXPECT_EQ(r.manager.current_state(), r.plant.truth());
}

TEST(Manager, PublishesTheLifeOfARequestInOrder) {
  Rig r;
  const RequestId id = r.play("ana", 0, disc_in(0, 3));
  r.plant.run_all();
  std::vector<RequestState> seen;
  for (const auto& s : r.plant.statuses())
    if (s.id == id) seen.push_back(s.state);
  const std::vector<RequestState> want{RequestState::Queued, RequestState::Assigned, RequestState::Executing,
                                       RequestState::Playing};
  EXPECT_EQ(seen, want);
}

TEST(Manager, ColumnsWorkInParallel) {
  Rig one;
  const RequestId single = one.play("u0", 0, disc_in(0, 40));
  one.plant.run_all();
  const TimeUs alone = one.manager.request(single)->playing_at;

  Rig five;
  std::vector<RequestId> ids;
  for (int c = 0; c < 5; ++c) ids.push_back(five.play("u" + std::to_string(c), c, disc_in(c, 40)));
  five.plant.run_all();
  TimeUs last = 0;
  for (RequestId id : ids) {
    ASSERT_EQ(five.state(id), RequestState::Playing);
    last = std::max(last, five.manager.request(id)->playing_at);
  }
  // Five columns at once take about as long as one, far less than five in a row.
  EXPECT_LT(last, alone + secs(1.0));
}

TEST(Manager, UsesAnotherColumnsPlayerOnlyWhenTheDiscsColumnHasNoneFree) {
  Rig r;
  std::vector<RequestId> local;
  for (int i = 0; i < 3; ++i) local.push_back(r.play("l" + std::to_string(i), i, disc_in(0, 10 + i)));
  r.plant.run_all();
  for (RequestId id : local) {
    ASSERT_EQ(r.state(id), RequestState::Playing);
    EXPECT_EQ(r.cfg.column_of_player(r.manager.request(id)->player), 0);
  }
  const DiscId d = disc_in(0, 50);
  const RequestId cross = r.play("x", 10, d);
  r.plant.run_all();
  ASSERT_EQ(r.state(cross), RequestState::Playing);
  const int p = r.manager.request(cross)->player;
  EXPECT_NE(r.cfg.column_of_player(p), 0);
  EXPECT_EQ(r.plant.truth().player_disc(p), d);
  bool rotated = false;
  for (const Action& a : r.plant.sent()) rotated |= a.kind == ActionKind::Rotate;
  EXPECT_TRUE(rotated);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();

  // One of column 0's players frees up: the next request stays in its column.
  accepted(r.manager.stop("l1", r.plant.now()));
  r.plant.run_all();
  const RequestId again = r.play("y", 11, disc_in(0, 60));
  r.plant.run_all();
  ASSERT_EQ(r.state(again), RequestState::Playing);
  EXPECT_EQ(r.cfg.column_of_player(r.manager.request(again)->player), 0);
}

TEST(Manager, CrossColumnDiscReturnsToAShelfOfItsNewColumn) {
  Rig r;
  for (int i = 0; i < 3; ++i) r.play("l" + std::to_string(i), i, disc_in(1, i));
  const DiscId d = disc_in(1, 70);
  const RequestId cross = r.play("x", 9, d);
  r.plant.run_all();
  ASSERT_EQ(r.state(cross), RequestState::Playing);
  const int col = r.cfg.column_of_player(r.manager.request(cross)->player);
  accepted(r.manager.stop("x", r.plant.now()));
  r.plant.run_all();
  EXPECT_EQ(r.plant.truth().where(d).kind, PlaceKind::Shelf);
  EXPECT_EQ(r.plant.truth().where(d).column, col);
  EXPECT_EQ(r.manager.current_state(), r.plant.truth());
}

// Random streams of plays, stops and cancels: no agent ever runs two actions
// at once, no gripper touches the carousel while it turns or before the
// rotation bringing its disc has ended, and the manager's current state is the
// truth when everything has settled.
class RandomStreams : public ::testing::TestWithParam<int> {};

TEST_P(RandomStreams, KeepTheNetsInvariants) {
  PlantConfig cfg = small_config();
  cfg.housekeeper.enabled = GetParam() % 2 == 0;
  Rig r(cfg);
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  std::uniform_int_distribution<int> disc(0, cfg.discs - 1);
  std::uniform_int_distribution<int> post(0, cfg.posts - 1);
  std::uniform_int_distribution<int> action(0, 9);
  std::exponential_distribution<double> gap(1.0 / 4.0);
  for (int step = 0; step < 400; ++step) {
    r.plant.advance(secs(gap(rng)));
    const std::string user = "u" + std::to_string(post(rng));
    const int a = action(rng);
    if (a < 6)
      (void)r.manager.play({user, post(rng), disc(rng)}, r.plant.now());
    else if (a < 9)
      (void)r.manager.stop(user, r.plant.now());
    else if (auto live = r.manager.requests(); !live.empty())
      (void)r.manager.cancel(live[static_cast<std::size_t>(step) % live.size()].id, r.plant.now());
  }
  for (const auto& s : r.manager.requests()) (void)r.manager.stop(s.user, r.plant.now());
  r.plant.run_all();
  for (const auto& s : r.manager.requests()) (void)r.manager.stop(s.user, r.plant.now());
  r.plant.run_all();
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
  EXPECT_TRUE(r.manager.requests().empty());
  EXPECT_EQ(r.manager.current_state(), r.plant.truth());
  for (DiscId d = 0; d < cfg.discs; ++d) EXPECT_EQ(r.plant.truth().where(d).kind, PlaceKind::Shelf) << "disc " << d;
  // A pick from a slot before the rotation bringing it has ended would be a
  // pick from an unaligned slot, which the fake plant refuses: no violation
  // above proves it did not happen, provided transfers happened at all.
  int picks_from_carousel = 0;
  for (const Action& s : r.plant.sent())
    picks_from_carousel += s.kind == ActionKind::Pick && s.place.kind == PlaceKind::CarouselSlot;
  EXPECT_GT(picks_from_carousel, 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomStreams, ::testing::Range(1, 9));

// What differs between two plant states, for readable failures.
std::string difference(const PlantState& a, const PlantState& b) {
  for (DiscId d = 0; d < a.discs(); ++d)
    if (a.where(d) != b.where(d))
      return "disc " + std::to_string(d) + ": " + to_string(a.where(d)) + " vs " + to_string(b.where(d));
  for (int c = 0; c < a.columns(); ++c)
    if (a.gripper_level(c) != b.gripper_level(c)) return "gripper level of column " + std::to_string(c);
  for (int p = 0; p < a.players(); ++p)
    if (a.player_mode(p) != b.player_mode(p)) return "mode of player " + std::to_string(p);
  for (int q = 0; q < a.posts(); ++q)
    if (a.post_player(q) != b.post_player(q)) return "connection of post " + std::to_string(q);
  if (a.carousel_angle() != b.carousel_angle()) return "carousel angle";
  return a == b ? "" : "something else";
}

TEST(Manager, PredictedStateIsTheStateAfterTheWholeNet) {
  Rig r;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> disc(0, r.cfg.discs - 1);
  int checked = 0;
  for (int round = 0; round < 200; ++round) {
    const int post = round % 10;  // fewer listeners than players, so the lists drain
    (void)r.manager.stop("p" + std::to_string(post), r.plant.now());
    (void)r.manager.play({"p" + std::to_string(post), post, disc(rng)}, r.plant.now());
    r.plant.advance(secs(round % 3 == 0 ? 20.0 : 0.5));
    // When every macro action is in the net (the lists are empty) and with
    // no new input, executing the whole net must reach the predicted state.
    const ManagerSnapshot s = r.manager.snapshot();
    if (s.pending_macros > 0 || s.net_actions == 0) continue;
    const PlantState predicted = r.manager.predicted_state();
    r.plant.run_all();
    EXPECT_EQ(difference(r.manager.current_state(), predicted), "") << "round " << round;
    EXPECT_EQ(difference(r.plant.truth(), predicted), "") << "round " << round;
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
}

TEST(Manager, VirtualStateHasTheActionsInFlight) {
  Rig r;
  const DiscId d = disc_in(3, 20);
  r.play("a", 0, d);
  // Advance into the first move: the virtual state has the gripper at the shelf.
  r.plant.advance(secs(0.05));
  EXPECT_EQ(r.manager.current_state().gripper_level(3), 0);
  EXPECT_EQ(r.manager.virtual_state().gripper_level(3), 20);
  EXPECT_EQ(r.manager.predicted_state().where(d).kind, PlaceKind::Player);
}

TEST(Manager, PriorityFactorOrdersAColumnsList) {
  Rig r;
  // Keep column 4's gripper busy, then queue a near and a far disc.
  r.play("busy", 0, disc_in(4, 1));
  const RequestId far = r.play("vip", 1, disc_in(4, 90));
  const RequestId near = r.play("plain", 2, disc_in(4, 80));
  ASSERT_TRUE(std::holds_alternative<double>(r.manager.set_priority("vip", 0.1, r.plant.now())));
  (void)near;
  r.plant.run_all();
  EXPECT_LT(r.manager.request(far)->playing_at, r.manager.request(near)->playing_at);
}

TEST(Manager, RejectsBadRequestsWithTheReason) {
  Rig r;
  auto code = [&](const Result<RequestId>& res) {
    return std::holds_alternative<Rejection>(res) ? std::get<Rejection>(res).code : RejectReason::Malformed;
  };
  auto reason = [&](const Result<RequestId>& res) { return std::get<Rejection>(res).reason; };
  const TimeUs now = r.plant.now();
  auto unknown = r.manager.play({"a", 0, 480}, now);
  EXPECT_EQ(code(unknown), RejectReason::UnknownDisc);
  EXPECT_NE(reason(unknown).find("480"), std::string::npos);
  EXPECT_EQ(code(r.manager.play({"a", 30, 1}, now)), RejectReason::UnknownPost);
  EXPECT_EQ(code(r.manager.play({"", 0, 1}, now)), RejectReason::Malformed);
  r.play("a", 0, 1);
  EXPECT_EQ(code(r.manager.play({"a", 1, 2}, now)), RejectReason::UserListening);
  EXPECT_EQ(code(r.manager.play({"b", 0, 2}, now)), RejectReason::PostBusy);
  auto busy = r.manager.play({"b", 1, 1}, now);
  EXPECT_EQ(code(busy), RejectReason::DiscBusy);
  r.plant.run_all();
  auto playing = r.manager.play({"b", 1, 1}, r.plant.now());
  EXPECT_NE(reason(playing).find("playing"), std::string::npos);
  EXPECT_EQ(code(r.manager.stop("nobody", now)), RejectReason::NothingToStop);
  EXPECT_EQ(code(r.manager.cancel(999, now)), RejectReason::UnknownRequest);
  const auto bad_priority = r.manager.set_priority("a", -1.0, now);
  ASSERT_TRUE(std::holds_alternative<Rejection>(bad_priority));
  EXPECT_EQ(std::get<Rejection>(bad_priority).code, RejectReason::BadPriority);
  // Nothing already accepted was disturbed.
  EXPECT_EQ(r.manager.requests().size(), 1u);
  EXPECT_EQ(r.manager.requests()[0].state, RequestState::Playing);
}

TEST(Manager, DisqualifiesAnOverRequestingUser) {
  PlantConfig cfg = small_config();
  cfg.users.max_requests_per_window = 3;
  cfg.users.window_s = 60;
  cfg.users.disqualify_s = 300;
  Rig r(cfg);
  for (int i = 0; i < 3; ++i) {
    const RequestId id = r.play("greedy", i, disc_in(0, i));
    accepted(r.manager.cancel(id, r.plant.now()));
  }
  auto fourth = r.manager.play({"greedy", 5, disc_in(0, 9)}, r.plant.now());
  ASSERT_TRUE(std::holds_alternative<Rejection>(fourth));
  auto later = r.manager.play({"greedy", 5, disc_in(0, 9)}, r.plant.now() + secs(1));
  ASSERT_TRUE(std::holds_alternative<Rejection>(later));
  EXPECT_EQ(std::get<Rejection>(later).code, RejectReason::UserDisqualified);
  // Everyone else is still served.
  const RequestId other = r.play("kind", 1, disc_in(1, 1));
  r.plant.run_all();
  EXPECT_EQ(r.state(other), RequestState::Playing);
  // The disqualification ends.
  auto after = r.manager.play({"greedy", 6, disc_in(2, 2)}, r.plant.now() + secs(400));
  EXPECT_TRUE(std::holds_alternative<RequestId>(after));
}

TEST(Manager, CancelWhileQueuedAndWhileInTransit) {
  Rig r;
  r.play("first", 0, disc_in(2, 5));
  const RequestId queued = r.play("second", 1, disc_in(2, 60));
  accepted(r.manager.cancel(queued, r.plant.now()));
  EXPECT_EQ(r.state(queued), RequestState::Cancelled);
  const RequestId moving = r.play("third", 2, disc_in(3, 50));
  r.plant.advance(secs(1.0));
  ASSERT_EQ(r.state(moving), RequestState::Executing);
  accepted(r.manager.abandon(moving, r.plant.now()));
  EXPECT_EQ(r.state(moving), RequestState::Abandoned);
  r.plant.run_all();
  // The abandoned disc went to a player, was stopped at once and came home.
  EXPECT_EQ(r.plant.truth().where(disc_in(3, 50)).kind, PlaceKind::Shelf);
  EXPECT_EQ(r.plant.truth().post_player(2), -1);
  EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
}

TEST(Manager, AFailedActionIsReplannedAndTheUserServed) {
  Rig r;
  r.plant.fail_next(linear_element(1));
  const RequestId id = r.play("a", 0, disc_in(1, 30));
  r.plant.run_all();
  EXPECT_EQ(r.state(id), RequestState::Playing);
  bool replanned = false;
  for (const auto& s : r.plant.statuses()) replanned |= s.id == id && s.reason.find("replanned") != std::string::npos;
  EXPECT_TRUE(replanned);
}

TEST(Manager, AMissingReportTimesOutTakesTheAgentOutAndFailsTheRequest) {
  Rig r;
  r.plant.hang_next(player(3));  // the first player of column 1
  const RequestId id = r.play("a", 0, disc_in(1, 2));
  r.plant.run_all();
  EXPECT_FALSE(r.manager.agent_in_service(player(3)));
  // The disc was on the hung player: uncertain, so the request cannot be retried.
  EXPECT_EQ(r.state(id), RequestState::Failed);
  EXPECT_NE(r.manager.request(id)->reason.find("player/3"), std::string::npos);
  const auto again = r.manager.play({"b", 1, disc_in(1, 2)}, r.plant.now());
  ASSERT_TRUE(std::holds_alternative<Rejection>(again));
  EXPECT_EQ(std::get<Rejection>(again).code, RejectReason::DiscUnavailable);
  // Others are served by the remaining players.
  const RequestId other = r.play("c", 2, disc_in(1, 3));
  r.plant.run_all();
  EXPECT_EQ(r.state(other), RequestState::Playing);
  EXPECT_NE(r.manager.request(other)->player, 3);
}

// Devices that keep refusing a disc (they disagree with the manager about
// where it is: a gripper finds empty the player that should hold it) do not
// get the same recovery for ever: after a few failures the disc is
// uncertain until an audit, and the column serves others.
TEST(Manager, ADiscWhoseActionsKeepFailingBecomesUncertainInsteadOfRetriedForEver) {
  Rig r;
  const DiscId d = disc_in(2, 7);
  const RequestId id = r.play("a", 0, d);
  r.plant.run_all();
  ASSERT_EQ(r.state(id), RequestState::Playing);
  r.plant.refuse_disc(d);
  accepted(r.manager.stop("a", r.plant.now()));
  const std::size_t sent_before = r.plant.sent().size();
  r.plant.run_all();  // ends: the disc's recovery is not planned again and again
  EXPECT_LT(r.plant.sent().size() - sent_before, 12u);
  const auto again = r.manager.play({"b", 1, d}, r.plant.now());
  ASSERT_TRUE(std::holds_alternative<Rejection>(again));
  EXPECT_EQ(std::get<Rejection>(again).code, RejectReason::DiscUnavailable);
  const RequestId other = r.play("c", 2, disc_in(2, 8));
  r.plant.run_all();
  EXPECT_EQ(r.state(other), RequestState::Playing);
}

TEST(Manager, ADeadGripperMakesItsColumnUnavailable) {
  Rig r;
  r.manager.on_agent_alive(linear_element(2), false, r.plant.now());
  const auto res = r.manager.play({"a", 0, disc_in(2, 2)}, r.plant.now());
  ASSERT_TRUE(std::holds_alternative<Rejection>(res));
  EXPECT_EQ(std::get<Rejection>(res).code, RejectReason::DiscUnavailable);
  r.manager.on_agent_alive(linear_element(2), true, r.plant.now());
  const RequestId id = r.play("a", 0, disc_in(2, 2));
  r.plant.run_all();
  EXPECT_EQ(r.state(id), RequestState::Playing);
}

TEST(Manager, MaintenanceTakesAPlayerOutAndBack) {
  Rig r;
  for (int p = 0; p < 3; ++p) r.manager.set_in_service(player(p), false, r.plant.now());
  const RequestId id = r.play("a", 0, disc_in(0, 2));
  r.plant.run_all();
  ASSERT_EQ(r.state(id), RequestState::Playing);
  EXPECT_GE(r.manager.request(id)->player, 3);  // via the carousel
  r.manager.set_in_service(player(0), true, r.plant.now());
  const RequestId local = r.play("b", 1, disc_in(0, 3));
  r.plant.run_all();
  EXPECT_EQ(r.manager.request(local)->player, 0);
}

}  // namespace
}  // namespace mhm::testing

namespace mhm::testing {
namespace {

TEST(Manager, RequestsSayWhatTheyWaitForAndGoOnWhenItIsBack) {
  Rig r;
  r.manager.on_agent_alive(switching_matrix(), false, r.plant.now());
  const RequestId id = r.play("a", 0, disc_in(1, 4));
  r.plant.run_all();
  EXPECT_EQ(r.state(id), RequestState::Queued);
  EXPECT_NE(r.manager.request(id)->reason.find("switching matrix is out of service"), std::string::npos);
  r.manager.on_agent_alive(switching_matrix(), true, r.plant.now());
  r.plant.run_all();
  EXPECT_EQ(r.state(id), RequestState::Playing);
  // After the "waiting" status came one that takes it back.
  bool waiting = false, cleared = false;
  for (const auto& s : r.plant.statuses()) {
    if (s.id != id) continue;
    if (s.reason.rfind("waiting:", 0) == 0)
      waiting = true;
    else if (waiting)
      cleared = true;
  }
  EXPECT_TRUE(cleared);
}

}  // namespace
}  // namespace mhm::testing

namespace mhm::testing {
namespace {

// A gripper's link cut while it works (a board cut off): the manager hears
// nothing of it for a while, and its action in flight waits for its word.
struct Silence {
  Rig r;
  AgentId gripper = linear_element(2);
  DiscId disc = disc_in(2, 6);
  RequestId id{0};
  // The link is cut as the gripper's pick of the disc goes out (its report
  // held up), or, with `lose_commands`, before its first command, which is lost.
  explicit Silence(bool lose_commands = false) {
    if (lose_commands) r.plant.cut(gripper, true);
    id = r.play("ana", 3, disc);
    for (int i = 0; i < 10000 && !sent_to_gripper(lose_commands); ++i) r.plant.advance(from_seconds(0.01));
    EXPECT_TRUE(sent_to_gripper(lose_commands));
    if (!lose_commands) r.plant.cut(gripper);
    r.manager.on_agent_alive(gripper, false, r.plant.now());
    r.plant.advance(from_seconds(20));  // the device ends its action meanwhile
  }
  bool sent_to_gripper(bool any) const {
    for (const Action& a : r.plant.sent())
      if (a.agent == gripper && (any || (a.kind == ActionKind::Pick && a.disc == disc))) return true;
    return false;
  }
  void back(const AgentReturn& status) { r.manager.on_agent_alive(gripper, true, r.plant.now(), status); }
  // The plant runs on: the request plays, and no device saw a command it could not do.
  void expect_served() {
    r.plant.run_all();
    EXPECT_EQ(r.state(id), RequestState::Playing) << r.manager.request(id)->reason;
    EXPECT_TRUE(r.plant.violations().empty()) << r.plant.violations().front();
  }
};

TEST(AgentSilence, AnActionEndedUnheardIsLearntFromTheStatusAndTheRequestPlays) {
  Silence s;
  EXPECT_EQ(s.r.state(s.id), RequestState::Queued);
  const std::vector<ActionReport> lost = s.r.plant.heal(s.gripper);  // past the lease: never delivered
  ASSERT_EQ(lost.size(), 1u);
  s.back(AgentReturn{.current = 0, .last = lost.back(), .restarted = false});
  s.expect_served();
}

TEST(AgentSilence, AReportHeldUpByAShortCutEndsTheActionWhenItArrives) {
  Silence s;
  const std::vector<ActionReport> held = s.r.plant.heal(s.gripper);
  ASSERT_EQ(held.size(), 1u);
  s.back(AgentReturn{
      .current = held.back().id, .last = std::nullopt, .restarted = false});  // its status written before its end
  for (const ActionReport& rep : held) s.r.manager.on_report(rep, s.r.plant.now());  // resent
  s.expect_served();
}

TEST(AgentSilence, ACommandThatNeverReachedItsAgentIsPlannedAgainAfterItsReturn) {
  Silence s(/*lose_commands=*/true);
  EXPECT_TRUE(s.r.plant.heal(s.gripper).empty());
  s.back(AgentReturn{});  // idle, and its latest end is older
  s.expect_served();
  bool told = false;
  for (const std::string& n : s.r.plant.notes()) told = told || n.find("never received action") != std::string::npos;
  EXPECT_TRUE(told);
}

TEST(AgentSilence, AnAgentNeverHeardAgainLeavesItsDiscUncertainAndTheRequestFails) {
  Silence s;
  s.r.plant.advance(from_seconds(s.r.cfg.planner.silence_bound_s));
  EXPECT_EQ(s.r.state(s.id), RequestState::Failed);
  const auto again = s.r.manager.play({"bob", 4, s.disc}, s.r.plant.now());
  ASSERT_TRUE(std::holds_alternative<Rejection>(again));
  EXPECT_EQ(std::get<Rejection>(again).code, RejectReason::DiscUnavailable);
}

TEST(AgentSilence, AReportLostWhileItsAgentIsHeardIsTakenFromItsNextStatus) {
  Rig r;
  const AgentId gripper = linear_element(2);
  r.plant.lose_next_report(ActionKind::Pick);
  const RequestId id = r.play("ana", 3, disc_in(2, 6));
  for (int i = 0; i < 10000 && !r.manager.awaits_word(gripper); ++i) r.plant.advance(from_seconds(0.01));
  ASSERT_TRUE(r.manager.awaits_word(gripper)) << "the pick's report is overdue";
  ASSERT_EQ(r.plant.reports_lost(), 1);
  const auto pick = std::find_if(r.plant.sent().rbegin(), r.plant.sent().rend(),
                                 [&](const Action& a) { return a.agent == gripper && a.kind == ActionKind::Pick; });
  ASSERT_NE(pick, r.plant.sent().rend());
  r.manager.on_agent_status(
      gripper, AgentReturn{.current = 0, .last = ActionReport{pick->id, gripper, true, ""}, .restarted = false},
      r.plant.now());
  EXPECT_FALSE(r.manager.awaits_word(gripper));
  r.plant.run_all();
  EXPECT_EQ(r.state(id), RequestState::Playing) << r.manager.request(id)->reason;
  EXPECT_TRUE(r.manager.agent_in_service(gripper));
}

TEST(AgentSilence, AnAgentStartedAgainBeforeItsEndIsPlannedAgainFromItsRecord) {
  Silence s;
  (void)s.r.plant.heal(s.gripper);
  // The fake device ended the pick, but the new process's record does not
  // hold that end (killed before it): here the device is put back as the
  // record says, as before the pick.
  s.r.plant.undo_last(s.gripper);
  s.back(AgentReturn{.current = 0, .last = std::nullopt, .restarted = true});
  s.expect_served();
}

TEST(AgentSilence, AnAgentStartedAgainWhoseRecordHoldsTheEndGoesOnFromIt) {
  Silence s;
  const std::vector<ActionReport> lost = s.r.plant.heal(s.gripper);
  ASSERT_EQ(lost.size(), 1u);
  s.back(AgentReturn{.current = 0, .last = lost.back(), .restarted = true});
  s.r.plant.run_all();
  EXPECT_EQ(s.r.state(s.id), RequestState::Playing) << s.r.manager.request(s.id)->reason;
}

}  // namespace
}  // namespace mhm::testing
