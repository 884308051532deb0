// The manager killed at random instants of a loaded run (the Manager and its
// Store destroyed without stopping, sometimes in the middle of a call) and
// restarted from the store file and the agents' truth: every accepted request
// ends done or failed with a reason, none is served twice, and the discs are
// where the truth says, in the manager and in the file.

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <ostream>
#include <random>
#include <set>

#include "library.hpp"
#include "temp_dir.hpp"

namespace mhm::testing {
namespace {

constexpr int kUsers = 20;
constexpr TimeUs kStep = 500'000;
const std::string kStillPlaying = "still playing after a manager restart";

struct Listener {
  UserId user;
  PostId post;
  RequestId request{0};
};

class Workload {
 public:
  Workload(Library& lib, unsigned seed) : lib_(lib), rng_(seed) {
    for (int u = 0; u < kUsers; ++u) users_.push_back({"user" + std::to_string(u), u});
  }

  // Users who have nothing going ask for a disc; those who have listened
  // long enough stop.
  void act(bool new_requests) {
    const TimeUs now = lib_.plant().now();
    for (Listener& l : users_) {
      const RequestStatus* s = l.request ? lib_.plant().last(l.request) : nullptr;
      if (s && !is_final(s->state)) {
        if (s->state == RequestState::Playing && s->playing_at >= 0 && now - s->playing_at > from_seconds(30))
          lib_.call([&](Manager& m) { return m.stop(l.user, now); });
        continue;
      }
      if (!new_requests || std::uniform_real_distribution<>(0, 1)(rng_) > 0.2) continue;
      const DiscId d = std::uniform_int_distribution<DiscId>(0, lib_.manager().config().discs - 1)(rng_);
      auto r = lib_.call([&](Manager& m) { return m.play({l.user, l.post, d}, now); });
      if (const auto* id = std::get_if<RequestId>(&r)) l.request = *id;
    }
  }

  std::mt19937& rng() { return rng_; }

 private:
  Library& lib_;
  std::mt19937 rng_;
  std::vector<Listener> users_;
};

RequestStatus last(Library& lib, RequestId id) {
  if (const RequestStatus* s = lib.plant().last(id)) return *s;
  ADD_FAILURE() << "request " << id << " has no status";
  return {};
}

bool all_final(FakePlant& plant) {
  std::map<RequestId, const RequestStatus*> last;
  for (const RequestStatus& s : plant.statuses()) last[s.id] = &s;
  for (const auto& [id, s] : last)
    if (!is_final(s->state)) return false;
  return true;
}

void expect_every_request_ended_properly(const FakePlant& plant) {
  std::map<RequestId, const RequestStatus*> last;
  std::map<RequestId, int> served;
  for (const RequestStatus& s : plant.statuses()) {
    last[s.id] = &s;
    if (s.state == RequestState::Playing && s.reason != kStillPlaying) ++served[s.id];
  }
  int done = 0;
  for (const auto& [id, s] : last) {
    EXPECT_TRUE(s->state == RequestState::Done || s->state == RequestState::Failed)
        << "request " << id << " ended " << to_string(s->state) << ": " << s->reason;
    EXPECT_FALSE(s->reason.empty()) << "request " << id;
    EXPECT_LE(served[id], 1) << "request " << id << " served twice";
    done += s->state == RequestState::Done;
  }
  EXPECT_GT(done, 10) << "the run served too little to mean anything";
  std::cout << "[ figures  ] " << last.size() << " requests accepted, " << done << " done, " << last.size() - done
            << " failed, 0 lost\n";
}

void expect_discs_where_the_truth_says(Library& lib) {
  const PlantState& truth = lib.plant().truth();
  const std::vector<Place> stored = lib.store().disc_locations();
  for (DiscId d = 0; d < truth.discs(); ++d) {
    EXPECT_EQ(lib.manager().current_state().where(d), truth.where(d)) << "disc " << d << " (manager)";
    EXPECT_EQ(stored[static_cast<std::size_t>(d)], truth.where(d)) << "disc " << d << " (store)";
  }
}

class KilledFiveTimes : public ::testing::TestWithParam<unsigned> {};

TEST_P(KilledFiveTimes, EveryAcceptedRequestEndsProperlyAndNoDiscIsLost) {
  TempDir dir;
  PlantConfig cfg = small_config();
  cfg.housekeeper.enabled = GetParam() % 2 == 0;  // housekeeping moves discs too
  Library lib(cfg, dir.file("mhm.db"));
  lib.start();
  Workload load(lib, GetParam());
  std::vector<TimeUs> kills;
  for (int k = 0; k < 5; ++k)
    kills.push_back(std::uniform_int_distribution<TimeUs>(10, 1200)(load.rng()) * kUsPerSecond);
  std::sort(kills.begin(), kills.end());

  std::size_t next_kill = 0;
  for (TimeUs t = 0; t < from_seconds(1300); t += kStep) {
    lib.plant().run_until(t);
    load.act(true);
    if (next_kill < kills.size() && t >= kills[next_kill]) {
      ++next_kill;
      // Half the kills land inside a Manager call, whose work is then lost.
      if (next_kill % 2 == 0)
        lib.kill_during([&](Manager& m) { m.tick(lib.plant().now()); });
      else
        lib.kill();
      lib.down_for(from_seconds(3));
      lib.start();
    }
  }
  // Drain: nobody asks any more; listeners stop; everything in motion ends.
  for (TimeUs t = lib.plant().now(); t < from_seconds(1300 + 3600) && !all_final(lib.plant()); t += kStep) {
    lib.plant().run_until(t);
    load.act(false);
  }
  lib.plant().run_all();
  EXPECT_EQ(lib.starts(), 6);
  EXPECT_TRUE(lib.plant().violations().empty()) << lib.plant().violations().front();
  expect_every_request_ended_properly(lib.plant());
  expect_discs_where_the_truth_says(lib);
}

INSTANTIATE_TEST_SUITE_P(Seeds, KilledFiveTimes, ::testing::Values(1u, 2u, 3u, 4u));

TEST(Restart, ARequestPlayingAtTheCrashGoesOnPlaying) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"ann", 3, 42}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(60));
  ASSERT_EQ(last(lib, id).state, RequestState::Playing);
  const std::size_t sent_before = lib.plant().sent().size();
  lib.kill();
  lib.down_for(from_seconds(2));
  lib.start();
  EXPECT_EQ(last(lib, id).state, RequestState::Playing);
  EXPECT_EQ(last(lib, id).reason, kStillPlaying);
  EXPECT_EQ(lib.plant().sent().size(), sent_before) << "nothing to redo for a playing disc";
  accepted(lib.call([&](Manager& m) { return m.stop("ann", lib.plant().now()); }));
  lib.plant().run_all();
  EXPECT_EQ(last(lib, id).state, RequestState::Done);
  expect_discs_where_the_truth_says(lib);
}

TEST(Restart, ARequestAcceptedInACallLostToTheCrashWasNeverAnnounced) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  lib.kill_during([&](Manager& m) { (void)m.play({"bob", 1, 7}, lib.plant().now()); });
  EXPECT_TRUE(lib.plant().statuses().empty()) << "a status escaped before its commit";
  EXPECT_TRUE(lib.plant().sent().empty()) << "a command escaped before its commit";
  lib.start();
  EXPECT_TRUE(lib.manager().requests().empty());
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"bob", 1, 7}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(60));
  EXPECT_EQ(last(lib, id).state, RequestState::Playing);
}

TEST(Restart, ADiscInTheGripperAtTheCrashIsDeliveredFromThere) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"cy", 2, 13}, lib.plant().now()); }));
  // Until the pick has ended: the disc is then in column 3's gripper.
  while (lib.plant().truth().where(13).kind != PlaceKind::Gripper) lib.plant().advance(100'000);
  lib.kill();
  lib.down_for(from_seconds(1));
  lib.start();
  EXPECT_EQ(lib.manager().current_state().where(13).kind, PlaceKind::Gripper);
  lib.plant().advance(from_seconds(60));
  EXPECT_EQ(last(lib, id).state, RequestState::Playing);
  EXPECT_TRUE(lib.plant().violations().empty());
}

// The manager dies while a delivery's disc is in its player: the plant did one
// more action than the manager heard of (`lost`), and perhaps the matrix never
// connected the post. The restarted manager goes on from where the plant is.
struct DiedInPlayer {
  const char* name;
  ActionKind lost;               // its report never came
  bool connect_hangs;            // the post was never connected
  PlayerMode mode;               // what the player then shows
  std::vector<ActionKind> rest;  // all the restarted manager still has to do
};

std::ostream& operator<<(std::ostream& os, const DiedInPlayer& c) { return os << c.name; }

class RestartWithTheDiscInItsPlayer : public ::testing::TestWithParam<DiedInPlayer> {
 protected:
  static constexpr DiscId kDisc = 42;
  static constexpr PostId kPost = 3;

  // Plays, and kills the manager right after the lost report; returns the request.
  RequestId die_in_player(Library& lib) {
    const DiedInPlayer& c = GetParam();
    lib.plant().lose_next_report(c.lost);
    if (c.connect_hangs) lib.plant().hang_next(switching_matrix());
    const RequestId id = accepted(lib.call([&](Manager& m) {
      return m.play({"ann", kPost, kDisc}, lib.plant().now());
    }));
    for (int i = 0; i < 600 && lib.plant().reports_lost() == 0; ++i) lib.plant().advance(100'000);
    EXPECT_EQ(lib.plant().reports_lost(), 1);
    EXPECT_EQ(last(lib, id).state, RequestState::Executing) << "the manager has not heard the end";
    lib.kill();
    lib.down_for(from_seconds(1));
    player_ = lib.plant().truth().where(kDisc).index;
    EXPECT_EQ(lib.plant().truth().where(kDisc).kind, PlaceKind::Player);
    EXPECT_EQ(player_, last(lib, id).player) << "the player chosen before the crash";
    EXPECT_EQ(lib.plant().truth().player_mode(player_), c.mode);
    const bool connected = !c.connect_hangs && c.lost != ActionKind::Place;
    EXPECT_EQ(lib.plant().truth().post_player(kPost), connected ? player_ : -1);
    return id;
  }

  std::multiset<ActionKind> sent_since(Library& lib, std::size_t from) {
    std::multiset<ActionKind> kinds;
    for (std::size_t i = from; i < lib.plant().sent().size(); ++i) kinds.insert(lib.plant().sent()[i].kind);
    return kinds;
  }

  int player_{-1};
};

TEST_P(RestartWithTheDiscInItsPlayer, GoesOnFromThereAndIsServedOnce) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  const RequestId id = die_in_player(lib);
  const std::size_t sent_before = lib.plant().sent().size();
  const TimeUs restarted = lib.plant().now();
  lib.start();
  lib.plant().advance(from_seconds(60));
  const RequestStatus playing = last(lib, id);
  ASSERT_EQ(playing.state, RequestState::Playing) << playing.reason;
  EXPECT_EQ(playing.player, player_);
  EXPECT_GE(playing.playing_at, restarted);
  if (GetParam().rest.empty()) {
    EXPECT_EQ(playing.reason, "playing after a manager restart");
  }
  const auto& rest = GetParam().rest;
  EXPECT_EQ(sent_since(lib, sent_before), std::multiset<ActionKind>(rest.begin(), rest.end()))
      << "only what the plant had not done: the disc is not sent home and fetched again";
  int served = 0;
  for (const RequestStatus& s : lib.plant().statuses()) served += s.id == id && s.state == RequestState::Playing;
  EXPECT_EQ(served, 1);
  EXPECT_EQ(lib.manager().snapshot().playing, 1);

  accepted(lib.call([&](Manager& m) { return m.stop("ann", lib.plant().now()); }));
  lib.plant().run_all();
  EXPECT_EQ(last(lib, id).state, RequestState::Done);
  EXPECT_EQ(lib.plant().truth().where(kDisc).kind, PlaceKind::Shelf);
  EXPECT_EQ(lib.plant().truth().post_player(kPost), -1);
  EXPECT_TRUE(lib.plant().violations().empty()) << lib.plant().violations().front();
  expect_discs_where_the_truth_says(lib);
}

// A request that is not playing yet can be cancelled: its delivery ends and is
// stopped at once, the disc going home.
class RestartBeforeItPlays : public RestartWithTheDiscInItsPlayer {};

TEST_P(RestartBeforeItPlays, CancelledTheDiscGoesHome) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  const RequestId id = die_in_player(lib);
  lib.start();
  accepted(lib.call([&](Manager& m) { return m.cancel(id, lib.plant().now()); }));
  lib.plant().run_all();
  EXPECT_EQ(last(lib, id).state, RequestState::Cancelled);
  for (const RequestStatus& s : lib.plant().statuses())
    EXPECT_FALSE(s.id == id && s.state == RequestState::Playing) << "a cancelled request played";
  EXPECT_EQ(lib.plant().truth().where(kDisc).kind, PlaceKind::Shelf);
  EXPECT_EQ(lib.plant().truth().post_player(kPost), -1);
  EXPECT_EQ(lib.plant().truth().player_mode(player_), PlayerMode::Empty);
  EXPECT_TRUE(lib.plant().violations().empty()) << lib.plant().violations().front();
  expect_discs_where_the_truth_says(lib);
}

const DiedInPlayer kDiedInPlayer[] = {
    {"PlayingToItsPost", ActionKind::Play, false, PlayerMode::Playing, {}},
    {"PlayingToNoPost", ActionKind::Play, true, PlayerMode::Playing, {ActionKind::Connect}},
    {"LoadedAndConnected", ActionKind::Load, false, PlayerMode::Loaded, {ActionKind::Play}},
    {"LoadedToNoPost", ActionKind::Load, true, PlayerMode::Loaded, {ActionKind::Play, ActionKind::Connect}},
    {"OnTheTray",
     ActionKind::Place,
     false,
     PlayerMode::Tray,
     {ActionKind::Load, ActionKind::Play, ActionKind::Connect}},
};

std::string case_name(const ::testing::TestParamInfo<DiedInPlayer>& param) { return param.param.name; }

INSTANTIATE_TEST_SUITE_P(Cases, RestartWithTheDiscInItsPlayer, ::testing::ValuesIn(kDiedInPlayer), case_name);
// Every case but the first, which is playing at once.
INSTANTIATE_TEST_SUITE_P(Cases, RestartBeforeItPlays,
                         ::testing::ValuesIn(std::begin(kDiedInPlayer) + 1, std::end(kDiedInPlayer)), case_name);

TEST(Audit, ListsAndRepairsADiscMovedByHand) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  PlantState truth = lib.plant().truth();
  const Place free_shelf = shelf_place(0, truth.shelves_per_column() - 1);
  ASSERT_EQ(truth.shelf(0, truth.shelves_per_column() - 1), kNoDisc);
  truth.put(5, free_shelf);  // an operator moved disc 5
  const AuditReport look = lib.call([&](Manager& m) { return m.audit(truth, false, lib.plant().now()); });
  ASSERT_EQ(look.differences.size(), 1u);
  EXPECT_EQ(look.differences[0].disc, 5);
  EXPECT_EQ(look.differences[0].agents, free_shelf);
  EXPECT_NE(look.text().find("disc 5"), std::string::npos) << look.text();
  EXPECT_NE(lib.manager().current_state().where(5), free_shelf) << "a look must not repair";

  const AuditReport fix = lib.call([&](Manager& m) { return m.audit(truth, true, lib.plant().now()); });
  EXPECT_TRUE(fix.repaired);
  EXPECT_EQ(lib.manager().current_state().where(5), free_shelf);
  EXPECT_EQ(lib.store().disc_locations()[5], free_shelf) << "the repair reaches the store";
  EXPECT_TRUE(lib.call([&](Manager& m) { return m.audit(truth, false, lib.plant().now()); }).differences.empty());
}

TEST(Audit, ADiscMadeUncertainByAHangIsPromisedToNobodyUntilFound) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  constexpr DiscId kDisc = 11;  // column 1, level 2: served by players 3 to 5
  lib.plant().hang_next(player(3));
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"dee", 0, kDisc}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(300));
  ASSERT_EQ(last(lib, id).state, RequestState::Failed) << last(lib, id).reason;
  ASSERT_EQ(lib.manager().persisted(lib.plant().now()).uncertain, std::vector<DiscId>{kDisc});
  auto again = lib.call([&](Manager& m) { return m.play({"eve", 4, kDisc}, lib.plant().now()); });
  ASSERT_TRUE(std::holds_alternative<Rejection>(again));
  EXPECT_EQ(std::get<Rejection>(again).code, RejectReason::DiscUnavailable);
  // The doubt is in the file, for a restart (which adopts the agents' truth).
  auto file = std::get<std::unique_ptr<store::Store>>(store::Store::open(lib.store().path(), small_config()));
  EXPECT_EQ(std::get<PersistedState>(file->load()).uncertain, std::vector<DiscId>{kDisc});
  const AuditReport fix = lib.call([&](Manager& m) { return m.audit(lib.plant().truth(), true, lib.plant().now()); });
  EXPECT_TRUE(fix.repaired);
  EXPECT_TRUE(lib.manager().persisted(lib.plant().now()).uncertain.empty());
  const RequestId found = accepted(lib.call([&](Manager& m) { return m.play({"eve", 4, kDisc}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(120));
  EXPECT_EQ(last(lib, found).state, RequestState::Playing) << last(lib, found).reason;
}

TEST(Audit, ListsAnUncertainDiscFoundWhereTheManagerBelievedIt) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  constexpr DiscId kDisc = 11;  // column 1: player 3 is nearest
  lib.plant().hang_next(player(3));
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"dee", 0, kDisc}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(300));
  ASSERT_EQ(last(lib, id).state, RequestState::Failed) << last(lib, id).reason;
  const Place in_player = lib.plant().truth().where(kDisc);
  ASSERT_EQ(in_player.kind, PlaceKind::Player);
  ASSERT_EQ(lib.manager().current_state().where(kDisc), in_player) << "no move to find: only the doubt";
  PlantState truth = lib.plant().truth();
  const Place free_shelf = shelf_place(0, truth.shelves_per_column() - 1);
  ASSERT_EQ(truth.shelf(0, truth.shelves_per_column() - 1), kNoDisc);
  truth.put(5, free_shelf);  // and an operator moved disc 5

  auto expect_both = [&](const AuditReport& r) {
    ASSERT_EQ(r.differences.size(), 2u) << r.text();
    EXPECT_EQ(r.differences[0].disc, 5);
    EXPECT_EQ(r.differences[0].kind, AuditDifference::Kind::Moved);
    EXPECT_EQ(r.differences[1].disc, kDisc);
    EXPECT_EQ(r.differences[1].kind, AuditDifference::Kind::Found);
    EXPECT_EQ(r.differences[1].manager, in_player);
    EXPECT_EQ(r.differences[1].agents, in_player);
    EXPECT_NE(r.text().find("disc 11: was uncertain, found at " + to_string(in_player) + "\n"), std::string::npos)
        << r.text();
  };
  const AuditReport look = lib.call([&](Manager& m) { return m.audit(truth, false, lib.plant().now()); });
  expect_both(look);
  EXPECT_NE(look.text().find("2 difference(s)\n"), std::string::npos) << look.text();
  EXPECT_EQ(lib.manager().persisted(lib.plant().now()).uncertain, std::vector<DiscId>{kDisc})
      << "a look must not repair";

  const AuditReport fix = lib.call([&](Manager& m) { return m.audit(truth, true, lib.plant().now()); });
  expect_both(fix);
  EXPECT_NE(fix.text().find("2 difference(s) repaired from the agents' truth"), std::string::npos) << fix.text();
  EXPECT_TRUE(lib.manager().persisted(lib.plant().now()).uncertain.empty());
  EXPECT_TRUE(lib.call([&](Manager& m) { return m.audit(truth, false, lib.plant().now()); }).differences.empty());
}

// A player that stopped by itself: the disc is where the manager believes,
// its mode is not. Listed, and repaired.
TEST(Audit, ListsAndRepairsAPlayerModeDifference) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  constexpr DiscId kDisc = 11;
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"dee", 0, kDisc}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(120));
  ASSERT_EQ(last(lib, id).state, RequestState::Playing) << last(lib, id).reason;
  const Place in_player = lib.manager().current_state().where(kDisc);
  ASSERT_EQ(in_player.kind, PlaceKind::Player);
  PlantState truth = lib.plant().truth();
  ASSERT_EQ(truth.player_mode(in_player.index), PlayerMode::Playing);
  truth.set_player_mode(in_player.index, PlayerMode::Loaded);

  const AuditReport look = lib.call([&](Manager& m) { return m.audit(truth, false, lib.plant().now()); });
  ASSERT_EQ(look.differences.size(), 1u) << look.text();
  EXPECT_EQ(look.differences[0].kind, AuditDifference::Kind::Mode);
  EXPECT_NE(look.text().find("disc 11: in " + to_string(in_player) + ", manager says playing, the player says loaded"),
            std::string::npos)
      << look.text();
  EXPECT_EQ(lib.manager().current_state().player_mode(in_player.index), PlayerMode::Playing)
      << "a look must not repair";
  const AuditReport fix = lib.call([&](Manager& m) { return m.audit(truth, true, lib.plant().now()); });
  EXPECT_EQ(fix.differences.size(), 1u) << fix.text();
  EXPECT_EQ(lib.manager().current_state().player_mode(in_player.index), PlayerMode::Loaded);
  EXPECT_TRUE(lib.call([&](Manager& m) { return m.audit(truth, false, lib.plant().now()); }).differences.empty());
}

TEST(Audit, ADiscNoAgentHasIsListedMissingAndStaysUncertain) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  PlantState truth = lib.plant().truth();
  const Place was = truth.where(7);
  truth.put(7, Place{});  // taken out by hand
  for (int round = 0; round < 2; ++round) {
    const AuditReport fix = lib.call([&](Manager& m) { return m.audit(truth, true, lib.plant().now()); });
    ASSERT_EQ(fix.differences.size(), 1u) << fix.text();
    EXPECT_EQ(fix.differences[0].kind, AuditDifference::Kind::Missing);
    const std::string said = round == 0 ? to_string(was) : "nowhere";
    EXPECT_NE(fix.text().find("disc 7: manager says " + said + ", no agent has it\n"), std::string::npos) << fix.text();
    EXPECT_EQ(lib.manager().persisted(lib.plant().now()).uncertain, std::vector<DiscId>{7});
  }
  auto again = lib.call([&](Manager& m) { return m.play({"fay", 1, 7}, lib.plant().now()); });
  ASSERT_TRUE(std::holds_alternative<Rejection>(again));
  EXPECT_EQ(std::get<Rejection>(again).code, RejectReason::DiscUnavailable);
}

}  // namespace
}  // namespace mhm::testing

namespace mhm::testing {
namespace {

TEST(AgentDeath, RequestsQueuedWhileTheMatrixIsDeadAreServedWhenItIsBack) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  lib.call([&](Manager& m) {
    m.on_agent_alive(switching_matrix(), false, lib.plant().now());
    return 0;
  });
  std::vector<RequestId> ids;
  for (int u = 0; u < 3; ++u)
    ids.push_back(accepted(lib.call([&](Manager& m) {
      return m.play({"w" + std::to_string(u), u, 10 + u}, lib.plant().now());
    })));
  lib.plant().advance(from_seconds(30));
  for (RequestId id : ids) EXPECT_EQ(last(lib, id).state, RequestState::Queued) << last(lib, id).reason;
  lib.call([&](Manager& m) {
    m.on_agent_alive(switching_matrix(), true, lib.plant().now());
    return 0;
  });
  lib.plant().advance(from_seconds(120));
  for (RequestId id : ids) EXPECT_EQ(last(lib, id).state, RequestState::Playing) << last(lib, id).reason;
}

}  // namespace
}  // namespace mhm::testing

namespace mhm::testing {
namespace {

TEST(Restart, ActionIdsGoOnFromTheStoreSoALateReportMatchesNoNewAction) {
  TempDir dir;
  Library lib(small_config(), dir.file("mhm.db"));
  lib.start();
  (void)accepted(lib.call([&](Manager& m) { return m.play({"ann", 3, 42}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(2));  // part of the delivery sent
  ASSERT_FALSE(lib.plant().sent().empty());
  ActionId last_before = 0;
  for (const Action& a : lib.plant().sent()) last_before = std::max(last_before, a.id);
  lib.kill();
  lib.down_for(from_seconds(60));
  lib.start();
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"bob", 4, 7}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(60));
  ASSERT_EQ(last(lib, id).state, RequestState::Playing);
  std::size_t after = 0;
  for (const Action& a : lib.plant().sent()) after += a.id > last_before ? 1 : 0;
  EXPECT_GT(after, 0u);
  // Every action sent after the restart has a new id, never one the plant saw before it.
  std::set<ActionId> seen;
  for (const Action& a : lib.plant().sent()) EXPECT_TRUE(seen.insert(a.id).second) << "action id " << a.id << " reused";
}

}  // namespace
}  // namespace mhm::testing
