// wait_lower_bound_s is a bound no policy beats: every policy, every rate,
// both shipped workloads, several seeds.
#include <gtest/gtest.h>

#include "mhm/core/high_level_planner.hpp"
#include "mhm/sim/simulation.hpp"

namespace mhm::sim {
namespace {

SimResult run(const std::string& workload, const std::string& policy, double rate, std::uint64_t seed, double hours) {
  auto plant = core::load_plant_config(std::string(MHM_SOURCE_DIR) + "/launch/plant.yaml");
  auto w = load_workload(std::string(MHM_SOURCE_DIR) + "/sim/workloads/" + workload + ".yaml");
  if (auto* e = std::get_if<core::ConfigError>(&plant)) throw std::runtime_error(e->message());
  if (auto* e = std::get_if<WorkloadError>(&w)) throw std::runtime_error(e->message());
  auto setup = make_setup(std::get<core::PlantConfig>(plant), std::get<Workload>(w), policy, rate, hours, seed);
  if (auto* e = std::get_if<std::string>(&setup)) throw std::runtime_error(*e);
  return Simulation(std::get<SimSetup>(std::move(setup))).run();
}

TEST(Bound, NoPolicyBeatsItOnTheKiosk) {
  for (const auto& policy : core::policy_names())
    for (double rate : {5.0, 15.0, 30.0})
      for (std::uint64_t seed : {1u, 2u}) {
        const SimResult r = run("kiosk", policy, rate, seed, 0.5);
        ASSERT_GT(r.served, 20u);
        EXPECT_GE(r.wait.mean_s, r.bound.mean_s) << policy << " at " << rate << "/min, seed " << seed;
        EXPECT_GT(r.bound.mean_s, 0.0);
        EXPECT_EQ(r.device_refusals, 0u) << "the planner commanded something impossible";
      }
}

TEST(Bound, NoPolicyBeatsItInTheLibrary) {
  for (const auto& policy : core::policy_names())
    for (double rate : {0.2, 0.6}) {
      const SimResult r = run("library", policy, rate, 3, 4.0);
      ASSERT_GT(r.served, 20u);
      EXPECT_GE(r.wait.mean_s, r.bound.mean_s) << policy << " at " << rate << "/min";
      EXPECT_EQ(r.device_refusals, 0u);
    }
}

}  // namespace
}  // namespace mhm::sim
