// The high-level planner under the paper's hypotheses (i)-(iii): one server,
// n macro actions known at once, known execution times. The greedy (spt)
// order must equal the optimum found by brute force for the sum of waits.

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "mhm/core/high_level_planner.hpp"

namespace mhm::core {
namespace {

// Sum over macro actions of the time from creation (all at 0) to the end of
// their execution, executing in `order`.
double sum_of_waits(const std::vector<double>& t, const std::vector<int>& order) {
  double clock = 0, total = 0;
  for (int i : order) {
    clock += t[static_cast<std::size_t>(i)];
    total += clock;
  }
  return total;
}

std::vector<int> planner_order(const std::string& policy, const std::vector<double>& t,
                               const std::vector<double>& priority) {
  HighLevelPlanner planner(1, make_policy(policy));
  for (std::size_t i = 0; i < t.size(); ++i) {
    MacroAction m;
    m.id = i + 1;
    m.column = 0;
    m.priority = priority.empty() ? 1.0 : priority[i];
    m.created = static_cast<TimeUs>(i);
    planner.add(m);
  }
  auto estimate = [&](const MacroAction& m) -> std::optional<double> { return t[m.id - 1]; };
  std::vector<int> order;
  while (auto id = planner.select(0, estimate, 0)) {
    order.push_back(static_cast<int>(*id - 1));
    planner.take(*id);
  }
  return order;
}

TEST(Greedy, EqualsTheBruteForceOptimumOnRandomInstances) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> dur(0.5, 30.0);
  for (int instance = 0; instance < 300; ++instance) {
    const int n = 2 + instance % 6;  // up to 7! = 5040 orders
    std::vector<double> t(static_cast<std::size_t>(n));
    for (auto& x : t) x = dur(rng);
    std::vector<int> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do best = std::min(best, sum_of_waits(t, perm));
    while (std::next_permutation(perm.begin(), perm.end()));
    const auto greedy = planner_order("spt", t, {});
    ASSERT_EQ(static_cast<int>(greedy.size()), n);
    EXPECT_NEAR(sum_of_waits(t, greedy), best, 1e-9) << "instance " << instance;
  }
}

TEST(Greedy, FifoIsNotOptimalButSptNeverLoses) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> dur(0.5, 30.0);
  int fifo_worse = 0;
  for (int instance = 0; instance < 200; ++instance) {
    std::vector<double> t(6);
    for (auto& x : t) x = dur(rng);
    const double spt = sum_of_waits(t, planner_order("spt", t, {}));
    const double fifo = sum_of_waits(t, planner_order("fifo", t, {}));
    EXPECT_LE(spt, fifo + 1e-9);
    fifo_worse += fifo > spt + 1e-9;
  }
  EXPECT_GT(fifo_worse, 150);
}

TEST(Greedy, FifoServesInArrivalOrder) {
  const std::vector<double> t{9, 1, 5, 3};
  EXPECT_EQ(planner_order("fifo", t, {}), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(planner_order("spt", t, {}), (std::vector<int>{1, 3, 2, 0}));
}

TEST(Greedy, ThePriorityFactorScalesTheEstimate) {
  const std::vector<double> t{10, 4};
  EXPECT_EQ(planner_order("spt", t, {0.2, 1.0}), (std::vector<int>{0, 1}));
  EXPECT_EQ(planner_order("spt", t, {1.0, 1.0}), (std::vector<int>{1, 0}));
}

TEST(Greedy, SkipsMacroActionsThatCannotExecuteYet) {
  HighLevelPlanner planner(2, make_policy("spt"));
  for (MacroId id = 1; id <= 3; ++id) planner.add({.id = id, .column = 1});
  auto estimate = [](const MacroAction& m) -> std::optional<double> {
    if (m.id == 1) return std::nullopt;  // e.g. no free player
    return static_cast<double>(10 - m.id);
  };
  EXPECT_EQ(planner.select(1, estimate, 0), MacroId{3});
  EXPECT_FALSE(planner.select(0, estimate, 0).has_value());
}

TEST(Policies, AreKnownByName) {
  for (const auto& name : policy_names()) EXPECT_NE(make_policy(name), nullptr) << name;
  EXPECT_EQ(make_policy("lifo"), nullptr);
}

}  // namespace
}  // namespace mhm::core
