// The housekeeper inside the running manager, over a simulated day: popular
// discs come nearer the players, idle grippers park where the demand is, and
// user work always comes first.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "fake_plant.hpp"
#include "mhm/core/housekeeper.hpp"

namespace mhm::testing {
namespace {

PlantConfig day_config() {
  PlantConfig cfg;
  cfg.housekeeper.enabled = true;
  cfg.housekeeper.idle_delay_s = 5.0;
  cfg.housekeeper.half_life_h = 2.0;
  cfg.users.max_requests_per_window = 1000;
  return cfg;
}

// Mean delivery time (shelf -> nearest player) of the given discs, as they are now.
double mean_delivery_s(const PlantState& s, const Housekeeper& hk, const std::vector<DiscId>& discs) {
  double sum = 0;
  for (DiscId d : discs) sum += hk.delivery_s(s.where(d).index);
  return sum / static_cast<double>(discs.size());
}

TEST(HousekeepingDay, BringsPopularDiscsNearerThePlayersAndParksAtTheDemand) {
  const PlantConfig cfg = day_config();
  FakePlant plant(cfg);
  Manager manager(cfg, plant, 0);
  plant.attach(manager);
  const TimingModel timing(cfg);
  const Housekeeper hk(cfg, timing);

  // Twenty favourites, spread over the columns, on the factory's low shelves
  // (far from the players at the top).
  std::vector<DiscId> favourites;
  for (int i = 0; i < 20; ++i) favourites.push_back(static_cast<DiscId>(i * 7 % cfg.discs));
  const double before = mean_delivery_s(plant.truth(), hk, favourites);

  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, favourites.size() - 1);
  std::exponential_distribution<double> gap(1.0 / 180.0);  // a quiet library: one request every 3 min
  for (int n = 0; n < 480; ++n) {                          // about a day
    plant.advance(from_seconds(gap(rng)));
    const std::string user = "u" + std::to_string(n % cfg.posts);
    (void)manager.play({user, n % cfg.posts, favourites[pick(rng)]}, plant.now());
    plant.advance(from_seconds(30));
    (void)manager.stop(user, plant.now());
  }
  plant.advance(from_seconds(600));  // let it settle
  const double after = mean_delivery_s(plant.truth(), hk, favourites);
  EXPECT_LT(after, 0.6 * before) << "before " << before << " s, after " << after << " s";
  EXPECT_TRUE(plant.violations().empty()) << plant.violations().front();
  EXPECT_EQ(manager.current_state(), plant.truth());

  // Each idle gripper waits at the level the housekeeper computes from the
  // real timing model and the learned popularity, or near enough that the
  // move would not pay.
  const auto popularity = manager.popularity(plant.now());
  for (int c = 0; c < cfg.columns; ++c) {
    const int want = hk.park_level(c, plant.truth(), popularity);
    const double missed = hk.expected_service_s(c, plant.truth().gripper_level(c), plant.truth(), popularity) -
                          hk.expected_service_s(c, want, plant.truth(), popularity);
    EXPECT_LT(missed, Housekeeper::kMinParkGainS) << "column " << c;
  }
}

TEST(HousekeepingDay, UserWorkComesFirst) {
  const PlantConfig cfg = day_config();
  FakePlant plant(cfg);
  Manager manager(cfg, plant, 0);
  plant.attach(manager);
  for (int i = 0; i < 30; ++i) {
    (void)manager.play({"u", 0, 0}, plant.now());
    plant.advance(from_seconds(20));
    (void)manager.stop("u", plant.now());
    plant.advance(from_seconds(20));
  }
  plant.advance(from_seconds(8));  // housekeeping has started somewhere
  const DiscId far = 5 * 90;       // column 0, level 90
  const TimeUs asked = plant.now();
  const RequestId id = accepted(manager.play({"v", 1, far}, asked));
  plant.run_until(asked + from_seconds(120));
  const RequestStatus* st = manager.request(id);
  ASSERT_EQ(st->state, RequestState::Playing);
  // At most one housekeeping move (a few seconds) ran ahead of the user.
  const TimingModel timing(cfg);
  const TimeUs alone = timing.move(100, 90) + timing.pick() + timing.move(90, 100) + timing.place() + timing.load();
  EXPECT_LT(st->playing_at - asked, alone + from_seconds(12));
}

}  // namespace
}  // namespace mhm::testing
