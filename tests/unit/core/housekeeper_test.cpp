#include "mhm/core/housekeeper.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "mhm/core/statistics.hpp"

namespace mhm::core {
namespace {

// One column of `shelves` shelves with players just above them (the default shape).
PlantConfig column_config(int shelves, int discs) {
  PlantConfig cfg;
  cfg.columns = 1;
  cfg.column.shelves = shelves;
  cfg.column.player_levels = {shelves, shelves + 1, shelves + 2};
  cfg.discs = discs;
  return cfg;
}

// Disc k on shelf levels[k] of column 0.
PlantState layout(const PlantConfig& cfg, const std::vector<int>& levels) {
  PlantState s = PlantState::empty(cfg);
  for (std::size_t k = 0; k < levels.size(); ++k) s.put(static_cast<DiscId>(k), shelf_place(0, levels[k]));
  return s;
}

// What the manager will do with a proposal: one gripper task, assumed to succeed.
void apply(const HousekeepingMove& m, PlantState& s) {
  if (m.kind == HousekeepingMove::Kind::Park) {
    s.set_gripper_level(m.column, m.park_level);
    return;
  }
  ASSERT_EQ(s.shelf(m.column, m.from_level), m.disc);
  ASSERT_EQ(s.shelf(m.column, m.to_level), kNoDisc);
  s.put(m.disc, shelf_place(m.column, m.to_level));
  s.set_gripper_level(m.column, m.to_level);
}

// The next proposal, after the approach park that brings the gripper to the
// disc it relocates (that park is asserted to be one).
std::optional<HousekeepingMove> after_approach(const Housekeeper& hk, int column, PlantState& s,
                                               const std::vector<double>& pop) {
  auto m = hk.propose(column, s, pop);
  if (!m || m->kind != HousekeepingMove::Kind::Park) return m;
  apply(*m, s);
  auto next = hk.propose(column, s, pop);
  if (next && next->kind == HousekeepingMove::Kind::Relocate) {
    EXPECT_EQ(next->from_level, m->park_level) << "the approach goes to the disc";
    return next;
  }
  return m;
}

// Applies proposals until there is none; returns the number of relocations.
int settle(const Housekeeper& hk, int column, PlantState& s, const std::vector<double>& pop, int limit = 2000) {
  int relocations = 0;
  for (int step = 0; step < limit; ++step) {
    const auto m = hk.propose(column, s, pop);
    if (!m) return relocations;
    if (m->kind == HousekeepingMove::Kind::Relocate) ++relocations;
    apply(*m, s);
  }
  ADD_FAILURE() << "no convergence within " << limit << " proposals";
  return relocations;
}

// Sum over the column's discs of share * delivery time: what relocations minimise.
double mean_delivery(const Housekeeper& hk, const PlantState& s, int column, const std::vector<double>& pop) {
  double sum = 0, weight = 0;
  for (int l = 0; l < s.shelves_per_column(); ++l) {
    const DiscId d = s.shelf(column, l);
    if (d == kNoDisc) continue;
    sum += pop[static_cast<std::size_t>(d)] * hk.delivery_s(l);
    weight += pop[static_cast<std::size_t>(d)];
  }
  return sum / weight;
}

std::vector<double> zipf(int n, double exponent, std::mt19937& rng) {
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) w[static_cast<std::size_t>(k)] = std::pow(k + 1.0, -exponent);
  std::shuffle(w.begin(), w.end(), rng);
  return w;
}

TEST(Housekeeper, DeliveryAndServiceComeFromTheTimingModel) {
  const PlantConfig cfg = column_config(100, 2);
  const TimingModel timing(cfg);
  const Housekeeper hk(cfg, timing);
  const auto sec = [&](int a, int b) { return to_seconds(timing.move(a, b)); };
  EXPECT_DOUBLE_EQ(hk.delivery_s(0), sec(0, 100));
  EXPECT_DOUBLE_EQ(hk.delivery_s(99), sec(99, 100));
  const PlantState s = layout(cfg, {10, 80});
  const std::vector<double> pop{3.0, 1.0};
  const double handling = to_seconds(timing.pick() + timing.place());
  const double expected =
      0.75 * (sec(50, 10) + handling + sec(10, 100)) + 0.25 * (sec(50, 80) + handling + sec(80, 100));
  EXPECT_NEAR(hk.expected_service_s(0, 50, s, pop), expected, 1e-9);
  // No recorded request yet: both discs equally likely.
  const double uniform = 0.5 * (sec(50, 10) + handling + sec(10, 100)) + 0.5 * (sec(50, 80) + handling + sec(80, 100));
  EXPECT_NEAR(hk.expected_service_s(0, 50, s, {0.0, 0.0}), uniform, 1e-9);
}

TEST(Housekeeper, ParkLevelFollowsThePopularDiscs) {
  const PlantConfig cfg = column_config(100, 4);
  const Housekeeper hk(cfg, TimingModel(cfg));
  const PlantState s = layout(cfg, {5, 10, 15, 80});
  const int low = hk.park_level(0, s, {5.0, 8.0, 5.0, 1.0});
  EXPECT_GE(low, 5);
  EXPECT_LE(low, 15);
  EXPECT_EQ(hk.park_level(0, s, {0.1, 0.1, 0.1, 9.0}), 80);
  // The park level is where the expected service time is least.
  const std::vector<double> pop{5.0, 8.0, 5.0, 1.0};
  for (int l = 0; l < 100; ++l)
    EXPECT_GE(hk.expected_service_s(0, l, s, pop) + 1e-12, hk.expected_service_s(0, low, s, pop));
}

TEST(Housekeeper, ParkLevelIsNotTheMeanLevel) {
  // Popular discs gathered next to the players at the top, the rest spread
  // below. Every move pays v/a of acceleration whatever its length, so waiting
  // at the popular cluster beats waiting at the mean level of the distribution
  // (what the paper suggests): the timing model puts the gripper nearer the players.
  const PlantConfig cfg = column_config(100, 65);
  const Housekeeper hk(cfg, TimingModel(cfg));
  std::vector<int> levels;
  std::vector<double> pop;
  for (int l = 95; l < 100; ++l) levels.push_back(l), pop.push_back(12.0);          // 60 %
  for (int l = 0; l < 60; l += 1) levels.push_back(l), pop.push_back(40.0 / 60.0);  // 40 %
  const PlantState s = layout(cfg, levels);
  double mean = 0, total = 0;
  for (std::size_t k = 0; k < levels.size(); ++k) mean += pop[k] * levels[k], total += pop[k];
  mean /= total;  // about 71
  const int park = hk.park_level(0, s, pop);
  EXPECT_GE(park, 95);
  const int mean_level = static_cast<int>(std::lround(mean));
  EXPECT_LT(hk.expected_service_s(0, park, s, pop), hk.expected_service_s(0, mean_level, s, pop));

  // Two equal clusters at the ends: the mean level (the middle) is the worst of the three.
  const PlantState ends = layout(cfg, {0, 99});
  const int p = hk.park_level(0, ends, std::vector<double>(65, 1.0));
  EXPECT_EQ(p, 99) << "an end, the one nearer the players on a tie";
  EXPECT_LT(hk.expected_service_s(0, 99, ends, std::vector<double>(65, 1.0)),
            hk.expected_service_s(0, 50, ends, std::vector<double>(65, 1.0)));
}

TEST(Housekeeper, ProposesAParkOnceThenNothing) {
  const PlantConfig cfg = column_config(100, 100);
  const Housekeeper hk(cfg, TimingModel(cfg));
  std::vector<int> levels(100);
  std::iota(levels.begin(), levels.end(), 0);
  PlantState s = layout(cfg, levels);  // full: nothing can be relocated
  std::vector<double> pop(100, 0.0);
  pop[30] = 5.0;
  pop[31] = 5.0;
  s.set_gripper_level(0, 101);  // just served a player
  const auto m = hk.propose(0, s, pop);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, HousekeepingMove::Kind::Park);
  EXPECT_GE(m->park_level, 30);
  EXPECT_LE(m->park_level, 31);
  EXPECT_GT(m->gain_s, 0.0);
  apply(*m, s);
  EXPECT_FALSE(hk.propose(0, s, pop));
  s.set_gripper_level(0, m->park_level + 1);  // within one level: not worth a move
  EXPECT_FALSE(hk.propose(0, s, pop));
}

TEST(Housekeeper, NothingForABusyGripperOrAnEmptyColumn) {
  const PlantConfig cfg = column_config(10, 3);
  const Housekeeper hk(cfg, TimingModel(cfg));
  PlantState s = layout(cfg, {0, 1});
  s.put(2, gripper_place(0));
  EXPECT_FALSE(hk.propose(0, s, {1.0, 5.0, 1.0}));
  EXPECT_FALSE(hk.propose(0, PlantState::empty(cfg), {1.0, 5.0, 1.0}));
  EXPECT_THROW((void)hk.propose(0, layout(cfg, {0}), {1.0}), std::invalid_argument);
}

TEST(Housekeeper, PromotesAPopularDiscToTheBestFreeShelf) {
  const PlantConfig cfg = column_config(100, 3);
  const Housekeeper hk(cfg, TimingModel(cfg));
  PlantState s = layout(cfg, {0, 50, 90});
  const std::vector<double> pop{10.0, 1.0, 1.0};
  const auto m = hk.propose(0, s, pop);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, HousekeepingMove::Kind::Relocate);
  EXPECT_EQ(m->disc, 0);
  EXPECT_EQ(m->from_level, 0);
  EXPECT_EQ(m->to_level, 99);
  EXPECT_NEAR(m->gain_s, 10.0 / 12.0 * (hk.delivery_s(0) - hk.delivery_s(99)), 1e-9);
  apply(*m, s);
  // Then the others, in popularity order, each to the best shelf still free, then a park.
  EXPECT_EQ(settle(hk, 0, s, pop), 2);
  EXPECT_EQ(s.shelf(0, 99), 0);
  EXPECT_EQ(s.shelf(0, 98), 1);
  EXPECT_EQ(s.shelf(0, 97), 2);
}

TEST(Housekeeper, NearMeansNearThePlayersWhereverTheyAre) {
  PlantConfig cfg = column_config(100, 2);
  cfg.column.player_levels = {-3, -2, -1};  // players below the shelves
  cfg.column.carousel_level = -4;
  const Housekeeper hk(cfg, TimingModel(cfg));
  EXPECT_LT(hk.delivery_s(0), hk.delivery_s(99));
  PlantState s = layout(cfg, {99, 50});
  const std::vector<double> pop{10.0, 1.0};
  const auto m = after_approach(hk, 0, s, pop);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->disc, 0);
  EXPECT_EQ(m->to_level, 0);
  EXPECT_EQ(hk.return_shelf(0, 0, layout(cfg, {}), pop), 0);
  EXPECT_LE(hk.park_level(0, s, pop), 99);
  EXPECT_GE(hk.park_level(0, s, pop), 98);
}

TEST(Housekeeper, TheMostPopularDiscGetsTheNearShelfFirst) {
  const PlantConfig cfg = column_config(100, 2);
  const Housekeeper hk(cfg, TimingModel(cfg));
  // Disc 1 would gain more from shelf 99 (it is at the bottom), but disc 0 is
  // three times as popular: it comes first, disc 1 takes the next shelf.
  PlantState s = layout(cfg, {80, 0});
  const std::vector<double> pop{3.0, 1.0};
  const auto m = after_approach(hk, 0, s, pop);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, HousekeepingMove::Kind::Relocate);
  EXPECT_EQ(m->disc, 0);
  EXPECT_EQ(m->to_level, 99);
  apply(*m, s);
  EXPECT_EQ(settle(hk, 0, s, pop), 1);
  EXPECT_EQ(s.shelf(0, 98), 1);
}

TEST(Housekeeper, EvictsAnUnpopularDiscToMakeRoom) {
  // A full column but for the farthest shelf: the popular disc at level 1 can
  // only come near the players if the unpopular disc at 19 makes room.
  const PlantConfig cfg = column_config(20, 19);
  const Housekeeper hk(cfg, TimingModel(cfg));
  std::vector<int> levels;
  std::vector<double> pop;
  levels.push_back(1), pop.push_back(100.0);  // disc 0: popular, far
  levels.push_back(19), pop.push_back(0.0);   // disc 1: unpopular, nearest
  for (int l = 2; l < 19; ++l) levels.push_back(l), pop.push_back(5.0);
  PlantState s = layout(cfg, levels);
  const auto evict = after_approach(hk, 0, s, pop);
  ASSERT_TRUE(evict);
  EXPECT_EQ(evict->kind, HousekeepingMove::Kind::Relocate);
  EXPECT_EQ(evict->disc, 1);
  EXPECT_EQ(evict->from_level, 19);
  EXPECT_EQ(evict->to_level, 0);
  apply(*evict, s);
  const auto promote = after_approach(hk, 0, s, pop);
  ASSERT_TRUE(promote);
  EXPECT_EQ(promote->disc, 0);
  EXPECT_EQ(promote->to_level, 19);
  EXPECT_GE(promote->gain_s, evict->gain_s);
  apply(*promote, s);
  EXPECT_EQ(settle(hk, 0, s, pop), 0);
}

TEST(Housekeeper, TheApproachComesFirstAloneThenTheHandOff) {
  const PlantConfig cfg = column_config(100, 3);
  const Housekeeper hk(cfg, TimingModel(cfg));
  PlantState s = layout(cfg, {0, 50, 90});
  s.set_gripper_level(0, 101);
  const std::vector<double> pop{10.0, 1.0, 1.0};
  // A request arriving during the approach waits for that move only, not for a
  // pick, carry and place behind it.
  const auto approach = hk.propose(0, s, pop);
  ASSERT_TRUE(approach);
  EXPECT_EQ(approach->kind, HousekeepingMove::Kind::Park);
  EXPECT_EQ(approach->park_level, 0);
  apply(*approach, s);
  const auto hand_off = hk.propose(0, s, pop);
  ASSERT_TRUE(hand_off);
  EXPECT_EQ(hand_off->kind, HousekeepingMove::Kind::Relocate);
  EXPECT_EQ(hand_off->from_level, 0);
}

// The column's rate comes from the decayed counts (a steady lambda leaves
// lambda * half_life / ln 2 of weight); a move pays only while the waiting it
// may cause (lambda * T^2 / 2) stays below what it saves.
TEST(Housekeeper, ABusyColumnIsLeftAlone) {
  PlantConfig cfg = column_config(100, 3);
  cfg.housekeeper.half_life_h = 1.0;
  const Housekeeper hk(cfg, TimingModel(cfg));
  PlantState s = layout(cfg, {0, 50, 90});
  s.set_gripper_level(0, 0);
  EXPECT_NEAR(hk.column_rate_per_s(0, s, {3600.0, 0.0, 0.0}), std::log(2.0), 1e-12);
  // Quiet: 12 requests in the last hour-and-a-half or so; the favourite moves up.
  const auto quiet = hk.propose(0, s, {10.0, 1.0, 1.0});
  ASSERT_TRUE(quiet);
  EXPECT_EQ(quiet->kind, HousekeepingMove::Kind::Relocate);
  // Busy: the same shares at a request every few seconds; the hand-off would cost more than it
  // saves.
  EXPECT_FALSE(hk.propose(0, s, {10000.0, 1000.0, 1000.0}));
  EXPECT_GT(Housekeeper::exposure_s(1.0, 4.0), Housekeeper::exposure_s(0.5, 4.0));
  EXPECT_DOUBLE_EQ(Housekeeper::exposure_s(0.1, 4.0), 0.8);
}

TEST(Housekeeper, StaticPopularityConverges) {
  const PlantConfig cfg = column_config(100, 90);
  const Housekeeper hk(cfg, TimingModel(cfg));
  std::mt19937 rng(7);
  std::vector<int> levels(100);
  std::iota(levels.begin(), levels.end(), 0);
  std::shuffle(levels.begin(), levels.end(), rng);
  levels.resize(90);
  PlantState s = layout(cfg, levels);
  const std::vector<double> pop = zipf(90, 0.8, rng);
  const double before = mean_delivery(hk, s, 0, pop);
  // Each promotion lowers the objective; an eviction raises it, but the
  // promotions that follow it (at most two) bring it below where it was.
  double settled = before;
  int above = 0;  // relocations since the objective was last at its lowest
  int relocations = 0;
  for (int step = 0; step < 1000; ++step) {
    const auto m = hk.propose(0, s, pop);
    if (!m) break;
    apply(*m, s);
    if (m->kind != HousekeepingMove::Kind::Relocate) continue;
    ++relocations;
    const double now = mean_delivery(hk, s, 0, pop);
    above = now < settled ? 0 : above + 1;
    settled = std::min(settled, now);
    EXPECT_LE(above, 2) << "step " << step;
  }
  EXPECT_EQ(above, 0);
  EXPECT_FALSE(hk.propose(0, s, pop));
  EXPECT_GT(relocations, 5);
  EXPECT_LT(relocations, 300);
  const double after = mean_delivery(hk, s, 0, pop);
  // The best any arrangement can do: the k-th most popular on the k-th best shelf.
  std::vector<double> sorted = pop;
  std::sort(sorted.rbegin(), sorted.rend());
  double ideal = 0;
  for (int k = 0; k < 90; ++k) ideal += sorted[std::size_t(k)] * hk.delivery_s(99 - k);
  ideal /= std::accumulate(pop.begin(), pop.end(), 0.0);
  EXPECT_LT(after - ideal, 0.35 * (before - ideal)) << before << " -> " << after << ", best " << ideal;
  RecordProperty("mean_delivery_before_s", std::to_string(before));
  RecordProperty("mean_delivery_after_s", std::to_string(after));
}

// Relocations over rounds in which 19 discs of nearly equal popularity (1 +- 5 %)
// reshuffle their ranking, in a column full but for its farthest shelf.
int relocations_under_jitter(double hysteresis) {
  PlantConfig cfg = column_config(20, 19);
  cfg.housekeeper.hysteresis = hysteresis;
  const Housekeeper hk(cfg, TimingModel(cfg));
  std::vector<int> levels(19);
  std::iota(levels.begin(), levels.end(), 1);
  PlantState s = layout(cfg, levels);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(0.95, 1.05);
  int relocations = 0;
  for (int round = 0; round < 20; ++round) {
    std::vector<double> pop(19);
    for (double& w : pop) w = jitter(rng);
    relocations += settle(hk, 0, s, pop);
  }
  return relocations;
}

TEST(Housekeeper, NearlyEqualDiscsDoNotSwapBackAndForth) {
  EXPECT_EQ(relocations_under_jitter(0.25), 0);
  // The test bites: without hysteresis the same jitter moves discs back and forth.
  EXPECT_GT(relocations_under_jitter(0.0), 0);
}

TEST(Housekeeper, ReturnShelfFitsThePopularityRank) {
  const PlantConfig cfg = column_config(100, 100);
  const Housekeeper hk(cfg, TimingModel(cfg));
  // Discs 0..96 fill the column except levels 99, 50 and 0; disc k has weight k.
  std::vector<int> levels;
  for (int l = 0; l < 100; ++l)
    if (l != 99 && l != 50 && l != 0) levels.push_back(l);
  PlantState s = layout(cfg, levels);
  std::vector<double> pop(100);
  for (std::size_t k = 0; k < 97; ++k) pop[k] = static_cast<double>(levels[k]);  // as arranged
  pop[97] = 1000.0;                                                              // the favourite
  pop[98] = 50.0;                                                                // middling
  pop[99] = 0.0;                                                                 // nobody's
  EXPECT_EQ(hk.return_shelf(0, 97, s, pop), 99);
  EXPECT_EQ(hk.return_shelf(0, 98, s, pop), 50);
  EXPECT_EQ(hk.return_shelf(0, 99, s, pop), 0);
  s.put(97, shelf_place(0, 99));
  s.put(98, shelf_place(0, 50));
  s.put(99, shelf_place(0, 0));
  EXPECT_EQ(hk.return_shelf(0, 97, s, pop), -1) << "a full column has no shelf";
}

// A simulated day: taste drifts every hour, requests feed the statistics, and
// the idle grippers get a few housekeeping moves per hour. The favourites end
// up near the players.
TEST(Housekeeper, SimulatedDayBringsPopularDiscsNearThePlayers) {
  const PlantConfig cfg;  // 5 columns of 100 shelves, players at the top, 480 discs
  const Housekeeper hk(cfg, TimingModel(cfg));
  PlantState s = PlantState::initial(cfg);
  std::mt19937 rng(2026);
  std::vector<double> truth = zipf(cfg.discs, 0.8, rng);
  RequestStatistics stats(cfg.discs, 3600.0 * cfg.housekeeper.half_life_h);
  const auto top20 = [&](const PlantState& state) {
    std::vector<DiscId> order(static_cast<std::size_t>(cfg.discs));
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + 20, order.end(),
                      [&](DiscId a, DiscId b) { return truth[std::size_t(a)] > truth[std::size_t(b)]; });
    double sum = 0;
    for (int k = 0; k < 20; ++k) sum += hk.delivery_s(state.where(order[std::size_t(k)]).index);
    return sum / 20;
  };
  std::uniform_int_distribution<DiscId> any_disc(0, cfg.discs - 1);
  double start = 0;
  int moves = 0;
  for (int hour = 0; hour < 24; ++hour) {
    for (int k = 0; k < 5; ++k) std::swap(truth[std::size_t(any_disc(rng))], truth[std::size_t(any_disc(rng))]);
    if (hour == 0) start = top20(s);
    std::discrete_distribution<DiscId> request(truth.begin(), truth.end());
    const TimeUs hour_start = from_seconds(3600.0 * hour);
    for (int r = 0; r < 120; ++r) stats.record(request(rng), hour_start + from_seconds(30.0 * r));
    const std::vector<double> pop = stats.weights(hour_start + from_seconds(3600));
    for (int c = 0; c < cfg.columns; ++c)
      for (int m = 0; m < 15; ++m) {
        const auto move = hk.propose(c, s, pop);
        if (!move) break;
        apply(*move, s);
        ++moves;
      }
  }
  const double end = top20(s);
  RecordProperty("top20_delivery_start_s", std::to_string(start));
  RecordProperty("top20_delivery_end_s", std::to_string(end));
  RecordProperty("moves", moves);
  EXPECT_LT(end, 0.6 * start) << "top-20 mean delivery " << start << " s -> " << end << " s";
  EXPECT_LT(end, 1.0);
}

}  // namespace
}  // namespace mhm::core
