#include "mhm/sim/lower_bound.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "mhm/sim/workload.hpp"

namespace mhm::sim {
namespace {

constexpr core::TimeUs kS = core::kUsPerSecond;

TEST(Srpt, SingleJobTakesItsWorkOverTheSpeed) {
  EXPECT_DOUBLE_EQ(srpt_total_flow_s({{0, 6.0}}, 1.0), 6.0);
  EXPECT_DOUBLE_EQ(srpt_total_flow_s({{5 * kS, 6.0}}, 3.0), 2.0);
}

TEST(Srpt, ShortJobPreemptsTheLongOne) {
  // Long job (10) at 0, short (1) at 2: short runs 2..3, long ends at 11.
  EXPECT_DOUBLE_EQ(srpt_total_flow_s({{0, 10.0}, {2 * kS, 1.0}}, 1.0), 11.0 + 1.0);
}

TEST(Srpt, IsNoWorseThanAnyOrderOnSimultaneousJobs) {
  // All released at 0: SRPT is SPT, the best of all orders.
  std::vector<double> w = {4, 1, 3, 2};
  std::vector<BoundJob> jobs;
  for (double x : w) jobs.push_back({0, x});
  const double srpt = srpt_total_flow_s(jobs, 1.0);
  std::sort(w.begin(), w.end());
  double best = 1e18;
  do {
    double t = 0, sum = 0;
    for (double x : w) sum += (t += x);
    best = std::min(best, sum);
  } while (std::next_permutation(w.begin(), w.end()));
  EXPECT_DOUBLE_EQ(srpt, best);
}

TEST(WaitBound, TakesTheLargerRelaxation) {
  // Two requests at once, 3 s of gripper work each, one gripper: the second
  // waits for the first. Players are plenty.
  std::vector<BoundRequest> rs(2);
  for (auto& r : rs) {
    r.gripper_work_s = 3.0;
    r.load_s = 2.0;
    r.occupancy_s = 2.0 + 60.0 + 2.0;
  }
  const WaitBound b = wait_lower_bound(rs, 1, 10);
  EXPECT_DOUBLE_EQ(b.gripper_mean_s, (3.0 + 6.0 + 4.0) / 2);
  EXPECT_EQ(b.binding, "gripper");
  // One player for two long listeners released together: the second cannot
  // load before the first has finished its whole occupancy.
  const WaitBound p = wait_lower_bound(rs, 10, 1);
  EXPECT_EQ(p.binding, "player");
  EXPECT_DOUBLE_EQ(p.player_mean_s, (64.0 + 128.0 - 128.0 + 4.0) / 2);
  EXPECT_DOUBLE_EQ(p.mean_s, std::max(p.gripper_mean_s, p.player_mean_s));
}

}  // namespace
}  // namespace mhm::sim

namespace mhm::sim {
namespace {

// Mean busy time of a non-preemptive unit-speed job is start + work / 2; the
// fast-machine minimum is never above the best single-machine order.
TEST(MeanBusy, NeverAboveAnyNonPreemptiveOrder) {
  Rng rng(11);
  for (int instance = 0; instance < 200; ++instance) {
    std::vector<BoundJob> jobs;
    for (int j = 0; j < 5; ++j)
      jobs.push_back({static_cast<core::TimeUs>(uniform01(rng) * 10 * kS), 0.5 + 5 * uniform01(rng)});
    const double bound = least_total_mean_busy_s(jobs, 1.0);
    std::vector<int> order = {0, 1, 2, 3, 4};
    double best = 1e18;
    do {
      double t = 0, sum = 0;
      for (int j : order) {
        const auto& job = jobs[static_cast<std::size_t>(j)];
        t = std::max(t, core::to_seconds(job.release));
        sum += t + job.work_s / 2;
        t += job.work_s;
      }
      best = std::min(best, sum);
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_LE(bound, best + 1e-9) << "instance " << instance;
  }
}

TEST(MeanBusy, SingleJobIsItsMidPoint) {
  EXPECT_DOUBLE_EQ(least_total_mean_busy_s({{2 * kS, 4.0}}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(least_total_mean_busy_s({{0, 4.0}}, 2.0), 1.0);
}

}  // namespace
}  // namespace mhm::sim

namespace mhm::sim {
namespace {

// One gripper, non-preemptive: job j starts at or after its arrival + reach
// and, unless first, at least its setup after the previous job's end. The
// bound is never above the best of all orders.
TEST(OneMachineFlow, NeverAboveAnyOrderWithReachAndSetup) {
  Rng rng(23);
  for (int instance = 0; instance < 300; ++instance) {
    std::vector<SetupJob> jobs;
    for (int j = 0; j < 5; ++j)
      jobs.push_back({static_cast<core::TimeUs>(uniform01(rng) * 20 * kS), 3 * uniform01(rng), 3 * uniform01(rng),
                      0.5 + 5 * uniform01(rng)});
    const double bound = one_machine_flow_s(jobs);
    std::vector<int> order = {0, 1, 2, 3, 4};
    double best = 1e18;
    do {
      double t = -1e9, sum = 0;
      bool first = true;
      for (int k : order) {
        const auto& j = jobs[static_cast<std::size_t>(k)];
        const double release = core::to_seconds(j.release);
        const double start = std::max(release + j.reach_s, first ? -1e9 : t + j.setup_s);
        t = start + j.work_s;
        sum += t - release;
        first = false;
      }
      best = std::min(best, sum);
    } while (std::next_permutation(order.begin(), order.end()));
    // The stretched releases are rounded to the clock's microsecond.
    EXPECT_LE(bound, best + 1e-5) << "instance " << instance;
  }
}

TEST(OneMachineFlow, ALoneJobTakesItsReachAndWork) {
  EXPECT_NEAR(one_machine_flow_s({{2 * kS, 1.5, 0.7, 4.0}}), 5.5, 1e-9);
}

TEST(OneMachineFlow, TheSetupDelaysTheSecondOfTwoSimultaneousJobs) {
  // Both at 0, no reach: one runs 0..2, the other needs its 1 s setup, 3..5.
  EXPECT_NEAR(one_machine_flow_s({{0, 0.0, 1.0, 2.0}, {0, 0.0, 1.0, 2.0}}), 2.0 + 4.0, 1e-9);
}

TEST(WaitBound, AColumnGripperWorksAlone) {
  // Two requests at once in column 0, five grippers: the fast machine would
  // share them out, but only gripper 0 reaches column 0's shelves.
  std::vector<BoundRequest> rs(2);
  for (auto& r : rs) {
    r.gripper_work_s = 4.0;
    r.column = 0;
    r.column_work_s = 4.0;
    r.load_s = 2.0;
    r.occupancy_s = 100.0;
  }
  const WaitBound b = wait_lower_bound(rs, 5, 15);
  EXPECT_DOUBLE_EQ(b.gripper_mean_s, (4.0 + 8.0 + 4.0) / 2);
}

}  // namespace
}  // namespace mhm::sim
