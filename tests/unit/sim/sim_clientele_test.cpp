// The clientele mhm_sim and mhm_loadgen share: arrivals become the same
// people in both, a person is never two visitors at once, regulars get their
// factor set once, and a workload's posts become the plant's.
#include "mhm/sim/clientele.hpp"

#include <gtest/gtest.h>

#include <set>

namespace mhm::sim {
namespace {

Arrival arrival(std::uint64_t k, double priority = 1.0) {
  Arrival a;
  a.user = "u" + std::to_string(k);
  a.priority = priority;
  return a;
}

Workload with_population(std::optional<int> n) {
  Workload w;
  w.population = n;
  return w;
}

TEST(Clientele, WithoutAPopulationEveryArrivalIsItsOwnNewPerson) {
  Clientele c(with_population(std::nullopt), 1.0);
  for (std::uint64_t k = 0; k < 5; ++k) {
    const auto p = c.who(arrival(k));
    EXPECT_EQ(p.user, "u" + std::to_string(k));
    EXPECT_FALSE(p.set_priority);
    c.came(p.user);
  }
}

TEST(Clientele, APopulationMemberIsNeverTwoVisitorsAtOnce) {
  Clientele c(with_population(3), 1.0);
  // Arrivals 3 and 6 would both start at u0: the one here is skipped.
  std::set<UserId> here;
  for (std::uint64_t k : {0u, 3u, 6u}) {
    const auto p = c.who(arrival(k));
    EXPECT_TRUE(here.insert(p.user).second) << p.user << " is here already";
    c.came(p.user);
  }
  EXPECT_EQ(here, (std::set<UserId>{"u0", "u1", "u2"}));
  // All three are here: a fourth visitor is a stranger with the arrival's name.
  EXPECT_EQ(c.who(arrival(9)).user, "u9");
  // One leaves: the next arrival is that person again.
  c.left("u1");
  EXPECT_EQ(c.who(arrival(12)).user, "u1");
  EXPECT_EQ(c.here(), 2u) << "who() names a person; came() marks them here";
}

TEST(Clientele, TheSameArrivalsGiveTheSamePeople) {
  std::vector<UserId> first, second;
  for (auto* out : {&first, &second}) {
    Clientele c(with_population(10), 1.0);
    for (std::uint64_t k = 0; k < 40; ++k) {
      const auto p = c.who(arrival(k * 7 + 3));
      out->push_back(p.user);
      if (k % 3 == 0) c.came(p.user);
    }
  }
  EXPECT_EQ(first, second);
}

TEST(Clientele, RegularsOfAClassHaveTheirFactorSetOnce) {
  Clientele c(with_population(100), 1.0);
  const auto a = c.who(arrival(0, 0.5));
  EXPECT_EQ(a.user, "regular50-0");
  EXPECT_TRUE(a.set_priority);
  c.came(a.user);
  // Another of the class while the first is here: the next regular.
  const auto b = c.who(arrival(1, 0.5));
  EXPECT_EQ(b.user, "regular50-1");
  EXPECT_TRUE(b.set_priority);
  c.came(b.user);
  c.left(a.user);
  // The first one comes back: known already, factor not set again.
  const auto again = c.who(arrival(2, 0.5));
  EXPECT_EQ(again.user, "regular50-0");
  EXPECT_FALSE(again.set_priority);
  // The plant's default factor is no class: a population member.
  EXPECT_EQ(c.who(arrival(5, 1.0)).user, "u5");
}

TEST(Clientele, AnOverRequestingUserIsAlwaysThemselves) {
  Clientele c(with_population(2), 1.0);
  Arrival greedy = arrival(0, 0.5);
  greedy.user = "greedy1";
  greedy.over_requesting = true;
  c.came("greedy1");
  EXPECT_EQ(c.who(greedy).user, "greedy1");
  EXPECT_FALSE(c.who(greedy).set_priority);
}

TEST(PlantFor, TheWorkloadsPostsReplaceThePlants) {
  core::PlantConfig plant;
  plant.posts = 30;
  Workload w;
  auto same = plant_for(plant, w);
  ASSERT_TRUE(std::holds_alternative<core::PlantConfig>(same)) << std::get<std::string>(same);
  EXPECT_EQ(std::get<core::PlantConfig>(same).posts, 30);
  w.posts = 200;
  auto more = plant_for(plant, w);
  ASSERT_TRUE(std::holds_alternative<core::PlantConfig>(more)) << std::get<std::string>(more);
  EXPECT_EQ(std::get<core::PlantConfig>(more).posts, 200);
}

TEST(PlantFor, APlantTheWorkloadMakesInvalidIsRefusedNamingTheWorkload) {
  core::PlantConfig plant;
  Workload w;
  w.source = "odd.yaml";
  w.posts = 0;  // validate() refuses it; plant_for must too, saying why
  auto r = plant_for(plant, w);
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_NE(std::get<std::string>(r).find("posts overridden by workload odd.yaml"), std::string::npos)
      << std::get<std::string>(r);
}

}  // namespace
}  // namespace mhm::sim
