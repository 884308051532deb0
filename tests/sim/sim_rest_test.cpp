// The library comes back to rest: under a loaded kiosk day the planner never
// commands a physically impossible action, and once every user has gone
// every disc is back on a shelf (none stranded in a gripper or on a tray,
// no column deadlocked). The devices' own truth is the judge.
#include <gtest/gtest.h>

#include "mhm/core/high_level_planner.hpp"
#include "mhm/sim/report.hpp"
#include "mhm/sim/simulation.hpp"

namespace mhm::sim {
namespace {

SimResult kiosk(const std::string& policy, double rate, std::uint64_t seed, double hours) {
  auto plant = core::load_plant_config(std::string(MHM_SOURCE_DIR) + "/launch/plant.yaml");
  auto w = load_workload(std::string(MHM_SOURCE_DIR) + "/sim/workloads/kiosk.yaml");
  auto setup = make_setup(std::get<core::PlantConfig>(plant), std::get<Workload>(w), policy, rate, hours, seed);
  return Simulation(std::get<SimSetup>(std::move(setup))).run();
}

class Rest : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

TEST_P(Rest, EveryDiscBackOnAShelfAndNoImpossibleCommand) {
  const auto& [policy, rate] = GetParam();
  const SimResult r = kiosk(policy, rate, 1, 6.0);
  EXPECT_EQ(r.device_refusals, 0u) << summary_text(r);
  EXPECT_EQ(r.discs_out_of_place, 0u) << summary_text(r);
  for (double u : r.gripper_utilization) EXPECT_GT(u, 0.3) << "a column stalled\n" << summary_text(r);
}

INSTANTIATE_TEST_SUITE_P(Kiosk, Rest,
                         ::testing::Combine(::testing::Values("fifo", "spt"), ::testing::Values(20.0, 40.0)),
                         [](const auto& p) {
                           return std::get<0>(p.param) + "_" + std::to_string(static_cast<int>(std::get<1>(p.param)));
                         });

}  // namespace
}  // namespace mhm::sim
