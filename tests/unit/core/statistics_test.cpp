#include "mhm/core/statistics.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace mhm::core {
namespace {

constexpr double kHalfLifeS = 3600.0;
constexpr TimeUs kHalfLife = from_seconds(kHalfLifeS);

TEST(RequestStatistics, HalfLifeHalvesTheWeight) {
  RequestStatistics stats(10, kHalfLifeS);
  stats.record(3, 0);
  EXPECT_DOUBLE_EQ(stats.weight(3, 0), 1.0);
  EXPECT_NEAR(stats.weight(3, kHalfLife), 0.5, 1e-12);
  EXPECT_NEAR(stats.weight(3, 2 * kHalfLife), 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(stats.weight(4, kHalfLife), 0.0);
  stats.record(3, kHalfLife);
  EXPECT_NEAR(stats.weight(3, kHalfLife), 1.5, 1e-12);
  EXPECT_NEAR(stats.total(2 * kHalfLife), 0.75, 1e-12);
}

TEST(RequestStatistics, WeightsAndTotalAgree) {
  RequestStatistics stats(5, kHalfLifeS);
  for (int k = 0; k < 50; ++k) stats.record(k % 5, from_seconds(97.0 * k));
  const TimeUs now = from_seconds(10'000);
  const std::vector<double> w = stats.weights(now);
  ASSERT_EQ(w.size(), 5u);
  double sum = 0;
  for (int d = 0; d < 5; ++d) {
    EXPECT_DOUBLE_EQ(w[static_cast<std::size_t>(d)], stats.weight(d, now));
    sum += w[static_cast<std::size_t>(d)];
  }
  EXPECT_NEAR(stats.total(now), sum, 1e-12 * sum);
}

// The paper's example: the library's taste moves from Mahler to Sinatra. With
// steady request rates the decayed weights cross exactly one half-life after
// the switch, so the ranking flips within a few half-lives.
// The planner's cached weights are the weights of that instant, and a
// request at the same instant is counted in them at once.
TEST(RequestStatistics, CachedWeightsFollowEveryRecord) {
  RequestStatistics stats(5, kHalfLifeS);
  stats.record(1, 0);
  EXPECT_EQ(stats.weights_at(1'000'000), stats.weights(1'000'000));
  stats.record(3, 1'000'000);
  EXPECT_EQ(stats.weights_at(1'000'000), stats.weights(1'000'000));
  EXPECT_GT(stats.weights_at(1'000'000)[3], 0.0);
}

TEST(RequestStatistics, MahlerToSinatraRankingFlips) {
  constexpr DiscId kMahler = 0, kSinatra = 1;
  RequestStatistics stats(2, kHalfLifeS);
  const TimeUs every = from_seconds(60);
  TimeUs t = 0;
  for (; t < 24 * kHalfLife; t += every) stats.record(kMahler, t);
  const TimeUs switched = t;
  EXPECT_GT(stats.weight(kMahler, t), 0.0);
  EXPECT_EQ(stats.weight(kSinatra, t), 0.0);
  bool flipped_early = false;
  for (; t < switched + 3 * kHalfLife; t += every) {
    stats.record(kSinatra, t);
    if (t < switched + kHalfLife / 2) flipped_early |= stats.weight(kSinatra, t) > stats.weight(kMahler, t);
  }
  EXPECT_FALSE(flipped_early) << "half a half-life of Sinatra must not outweigh a day of Mahler";
  EXPECT_GT(stats.weight(kSinatra, t), 4.0 * stats.weight(kMahler, t));
}

// Weeks of operation with a short half-life: the reference time moves (rarely)
// and nothing overflows or loses the recent history.
TEST(RequestStatistics, NoOverflowOverWeeks) {
  RequestStatistics stats(3, 600.0);  // 10 min half-life: 6 weeks = 6048 half-lives
  const TimeUs week = from_seconds(7 * 24 * 3600.0);
  stats.record(0, 0);
  for (TimeUs t = 0; t <= 6 * week; t += from_seconds(3600)) stats.record(1, t);
  const TimeUs end = 6 * week;
  stats.record(2, end);
  EXPECT_TRUE(std::isfinite(stats.total(end)));
  EXPECT_DOUBLE_EQ(stats.weight(0, end), 0.0);  // long forgotten
  EXPECT_NEAR(stats.weight(2, end), 1.0, 1e-9);
  // Hourly requests with a 10 min half-life: 1 + 2^-6 + 2^-12 + ...
  EXPECT_NEAR(stats.weight(1, end), 1.0 / (1.0 - std::exp2(-6.0)), 1e-9);
  EXPECT_GT(stats.reference_time(), 5 * week);
  for (double w : stats.raw()) EXPECT_TRUE(std::isfinite(w));
}

TEST(RequestStatistics, RecordIsConstantTime) {
  // A million records over 100k discs: any per-record work proportional to the
  // number of discs would take minutes, not milliseconds.
  constexpr int kDiscs = 100'000;
  RequestStatistics stats(kDiscs, 60.0);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 1'000'000; ++k) stats.record(k % kDiscs, from_seconds(0.05 * k));
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(elapsed, 2.0);
  EXPECT_GT(stats.total(from_seconds(50'000)), 0.0);
}

TEST(RequestStatistics, RestoreGivesTheSameWeights) {
  RequestStatistics a(20, kHalfLifeS);
  for (int k = 0; k < 200; ++k) a.record((k * 7) % 20, from_seconds(31.0 * k));
  RequestStatistics b(20, kHalfLifeS);
  b.restore(a.raw(), a.reference_time());
  const TimeUs later = from_seconds(31.0 * 200 + 5000);
  for (DiscId d = 0; d < 20; ++d) EXPECT_DOUBLE_EQ(b.weight(d, later), a.weight(d, later));
  EXPECT_DOUBLE_EQ(b.total(later), a.total(later));
  a.record(5, later);
  b.record(5, later);
  EXPECT_DOUBLE_EQ(b.weight(5, later), a.weight(5, later));
}

TEST(RequestStatistics, MisuseThrows) {
  EXPECT_THROW(RequestStatistics(10, 0.0), std::invalid_argument);
  EXPECT_THROW(RequestStatistics(10, std::nan("")), std::invalid_argument);
  EXPECT_THROW(RequestStatistics(-1, 60.0), std::invalid_argument);
  RequestStatistics stats(10, 60.0);
  EXPECT_THROW(stats.record(10, 0), std::out_of_range);
  EXPECT_THROW(stats.record(-1, 0), std::out_of_range);
  EXPECT_THROW(stats.restore(std::vector<double>(9, 0.0), 0), std::invalid_argument);
  EXPECT_THROW(stats.restore(std::vector<double>(10, -1.0), 0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(stats.weight(99, 0), 0.0);  // an unknown disc was never requested
}

}  // namespace
}  // namespace mhm::core
