// The full plant as 23 processes over loopback DDS (UDP), time scaled 50x,
// each test on its own domain: plays served end to end with the discs where
// the manager says, a carousel transfer, columns working in parallel, and
// every mhmctl rejection path, and a hint sent with mhmctl fetching its disc
// ahead.

#include <algorithm>
#include <iostream>
#include <thread>

#include <gtest/gtest.h>

#include "plant_fixture.hpp"

namespace mhm::testing {
namespace {

using namespace std::chrono_literals;
using core::RejectReason;
using core::RequestState;

std::string test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name();
}

std::uint64_t accepted(const std::variant<std::uint64_t, core::Rejection>& r) {
  if (const auto* no = std::get_if<core::Rejection>(&r)) {
    ADD_FAILURE() << "refused: " << core::to_string(no->code) << ": " << no->reason;
    return 0;
  }
  return std::get<std::uint64_t>(r);
}

RequestState state_of(const std::optional<wire::RequestStatus>& s) {
  return s ? static_cast<RequestState>(s->state()) : RequestState::Queued;
}

// Discs the manager believes are on shelves of `column`, lowest level first.
std::vector<int> discs_in_column(const wire::PlantSnapshot& s, int column) {
  std::vector<std::pair<int, int>> by_level;
  for (std::size_t d = 0; d < s.disc_place().size(); ++d) {
    const auto& p = s.disc_place()[d];
    if (p.kind() == static_cast<std::uint8_t>(core::PlaceKind::Shelf) && p.column() == column) {
      by_level.emplace_back(p.index(), static_cast<int>(d));
    }
  }
  std::sort(by_level.begin(), by_level.end());
  std::vector<int> discs;
  for (auto& [level, d] : by_level) discs.push_back(d);
  return discs;
}

double wait_s(const wire::RequestStatus& s) { return core::to_seconds(s.playing_at_us() - s.accepted_at_us()); }

class PlantTest : public ::testing::Test {
 protected:
  void start(PlantOptions options = {}) {
    plant_ = std::make_unique<Plant>(test_name(), std::move(options));
    const std::string problem = plant_->start();
    ASSERT_EQ(problem, "");
    std::cout << "[ plant    ] domain " << plant_->domain() << ", discovered and serving in " << plant_->discovery_s()
              << " s\n";
    RecordProperty("discovery_s", std::to_string(plant_->discovery_s()));
  }

  // Plays and waits until it plays; returns its status.
  wire::RequestStatus play_until_playing(const std::string& user, int post, int disc) {
    const auto id = accepted(plant_->play(user, post, disc));
    const auto s = plant_->wait_for(id, RequestState::Playing, 30s);
    EXPECT_EQ(state_of(s), RequestState::Playing)
        << user << " disc " << disc << ": " << (s ? s->reason().to_string() : "no status");
    return s.value_or(wire::RequestStatus{});
  }

  void stop_until_done(const std::string& user, std::uint64_t id) {
    accepted(plant_->stop(user));
    EXPECT_EQ(state_of(plant_->wait_for(id, RequestState::Done, 30s)), RequestState::Done) << user;
  }

  wire::PlantSnapshot snapshot() {
    auto s = plant_->fresh_snapshot();
    EXPECT_TRUE(s.has_value());
    return s.value_or(wire::PlantSnapshot{});
  }

  std::unique_ptr<Plant> plant_;
};

TEST_F(PlantTest, PlaysServedEndToEndLeaveEveryDiscWhereTheManagerSays) {
  start();
  std::vector<std::pair<std::string, std::uint64_t>> listening;
  for (int i = 0; i < 6; ++i) {
    const std::string user = "listener" + std::to_string(i);
    const auto s = play_until_playing(user, i, 40 + 7 * i);  // discs across all columns
    // The disc is in the player the manager chose, by the player's own account.
    EXPECT_EQ(plant_->agents_truth().where(40 + 7 * i).kind, core::PlaceKind::Player) << user;
    listening.emplace_back(user, s.id());
  }
  for (const auto& [user, id] : listening) stop_until_done(user, id);

  // Quiescent (nothing in the net), the manager's database and the devices'
  // truth must agree on every disc.
  std::string differences = "never quiescent";
  const auto deadline = Clock::now() + 30s;
  while (!differences.empty() && Clock::now() < deadline) {
    const auto s = plant_->fresh_snapshot();
    if (s && s->net_actions() == 0 && s->in_flight() == 0) {
      differences = disc_differences(believed_state(*s, plant_->config()), plant_->agents_truth());
    }
    if (!differences.empty()) std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(differences, "");
  const auto s = snapshot();
  EXPECT_GE(s.served(), 6u);
  EXPECT_EQ(s.playing(), 0);
}

TEST_F(PlantTest, FourthRequestOfABusyColumnIsServedThroughTheCarousel) {
  start();
  const auto column0 = discs_in_column(snapshot(), 0);
  ASSERT_GE(column0.size(), 4u);
  const int ppc = plant_->config().players_per_column();
  for (int i = 0; i < ppc; ++i) {
    const auto s = play_until_playing("busy" + std::to_string(i), i, column0[static_cast<std::size_t>(i)]);
    EXPECT_EQ(plant_->config().column_of_player(s.player()), 0) << "the nearest free player is in the disc's column";
  }
  const int disc = column0[static_cast<std::size_t>(ppc)];
  const auto s = play_until_playing("fourth", ppc, disc);
  EXPECT_NE(plant_->config().column_of_player(s.player()), 0) << "served by player " << s.player();
  const core::Place truth = plant_->agents_truth().where(disc);
  EXPECT_EQ(truth.kind, core::PlaceKind::Player);
  EXPECT_EQ(truth.index, s.player()) << "the player of another column really holds the disc";
}

TEST_F(PlantTest, RequestsOnSeveralColumnsRunInParallel) {
  start();
  const auto first = snapshot();
  const int columns = plant_->config().columns;
  // One at a time: each request's wait is its own service time.
  double sequential_sum = 0.0;
  for (int c = 0; c < columns; ++c) {
    const int disc = discs_in_column(first, c).at(10);
    const auto s = play_until_playing("alone" + std::to_string(c), c, disc);
    sequential_sum += wait_s(s);
    stop_until_done("alone" + std::to_string(c), s.id());
  }
  // All at once, one per column, discs at similar levels.
  std::vector<std::uint64_t> ids;
  for (int c = 0; c < columns; ++c) {
    const int disc = discs_in_column(first, c).at(11);
    ids.push_back(accepted(plant_->play("together" + std::to_string(c), 10 + c, disc)));
  }
  core::TimeUs first_accept = core::kNever;
  core::TimeUs last_playing = 0;
  for (const auto id : ids) {
    const auto s = plant_->wait_for(id, RequestState::Playing, 30s);
    ASSERT_EQ(state_of(s), RequestState::Playing);
    first_accept = std::min<core::TimeUs>(first_accept, s->accepted_at_us());
    last_playing = std::max<core::TimeUs>(last_playing, s->playing_at_us());
  }
  const double together = core::to_seconds(last_playing - first_accept);
  std::cout << "[ parallel ] " << columns << " requests: one at a time " << sequential_sum << " s in all, together "
            << together << " s (plant time)\n";
  RecordProperty("sequential_s", std::to_string(sequential_sum));
  RecordProperty("together_s", std::to_string(together));
  // Serialised, together would take about the sum; in parallel about one
  // (plus the shared switching matrix and any housekeeping move under way).
  EXPECT_LT(together, 0.6 * sequential_sum);
}

TEST_F(PlantTest, MhmctlGivesTheRightReasonForEveryRejection) {
  start();
  const auto refused = [&](const std::vector<std::string>& args, const std::string& reason) {
    const auto r = plant_->mhmctl(args);
    EXPECT_EQ(r.code, 1) << "stdout: " << r.out << " stderr: " << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << "expected " << reason << " in: " << r.err;
  };
  refused({"play", "--user", "u1", "--post", "1", "--disc", "9999"}, "unknown_disc");
  refused({"play", "--user", "u1", "--post", "999", "--disc", "3"}, "unknown_post");
  refused({"play", "--user", "", "--post", "1", "--disc", "3"}, "malformed");

  const auto playing = plant_->mhmctl({"play", "--user", "alice", "--post", "2", "--disc", "7", "--wait", "30"});
  ASSERT_EQ(playing.code, 0) << playing.err;
  EXPECT_NE(playing.out.find("playing"), std::string::npos) << playing.out;
  refused({"play", "--user", "bob", "--post", "3", "--disc", "7"}, "disc_busy");
  refused({"play", "--user", "alice", "--post", "4", "--disc", "8"}, "user_listening");

  // Over-requesting: more attempts in the window than allowed disqualifies.
  const int limit = plant_->config().users.max_requests_per_window;
  for (int i = 0; i <= limit; ++i) (void)plant_->play("greedy", 5, 9999);
  refused({"play", "--user", "greedy", "--post", "5", "--disc", "9"}, "user_disqualified");

  const auto stopped = plant_->mhmctl({"stop", "--user", "alice"});
  EXPECT_EQ(stopped.code, 0) << stopped.err;
  refused({"stop", "--user", "alice"}, "nothing_to_stop");
  refused({"cancel", "--request", "987654"}, "unknown_request");

  // No manager on another domain: a clear error and its own exit code.
  const auto lonely =
      run_mhmctl({"--domain", std::to_string((plant_->domain() + 100) % 232 + 1), "--timeout", "1", "status"},
                 plant_->processes().log_dir());
  EXPECT_EQ(lonely.code, 3);
  EXPECT_NE(lonely.err.find("no plant snapshot"), std::string::npos) << lonely.err;
}

// A user looks at a disc's page (mhmctl hint): the manager fetches the disc
// ahead, loaded and paused in a player of its column by the player's own
// account; the request that follows only has its post to connect.
TEST_F(PlantTest, AHintFromMhmctlFetchesTheDiscAhead) {
  start();
  const auto column1 = discs_in_column(snapshot(), 1);
  ASSERT_GE(column1.size(), 30u);
  const int disc = column1[25];
  const auto hinted = plant_->mhmctl({"hint", "--user", "kim", "--post", "3", "--disc", std::to_string(disc)});
  ASSERT_EQ(hinted.code, 0) << hinted.err;
  // Fetched at once, or once a housekeeping move under way in the column ends.
  EXPECT_NE(hinted.out.find("hint accepted"), std::string::npos) << hinted.out;

  core::Place where;
  int player = -1;
  const auto deadline = Clock::now() + 30s;
  while (Clock::now() < deadline) {
    const auto truth = plant_->agents_truth();
    where = truth.where(disc);
    if (where.kind == core::PlaceKind::Player && truth.player_mode(where.index) == core::PlayerMode::Loaded) {
      player = where.index;
      break;
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GE(player, 0) << "disc " << disc << " is at " << core::to_string(where) << ", not loaded in a player";
  EXPECT_EQ(plant_->config().column_of_player(player), 1);

  const auto s = play_until_playing("kim", 3, disc);
  EXPECT_EQ(s.player(), player) << "the request took the fetched disc over";
  EXPECT_LT(wait_s(s), 1.0) << "only the post was left to connect (plant time)";
  stop_until_done("kim", s.id());

  const auto refused = plant_->mhmctl({"hint", "--user", "kim", "--post", "3", "--disc", "9999"});
  EXPECT_EQ(refused.code, 1) << refused.out;
  EXPECT_NE(refused.err.find("unknown_disc"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("hint refused"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace mhm::testing
