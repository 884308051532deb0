// Simulator throughput: events per second and simulated hours per wall-clock
// second, for both shipped workloads.
#include <benchmark/benchmark.h>

#include "mhm/sim/simulation.hpp"

namespace {

using namespace mhm;

sim::SimSetup setup(const std::string& workload, const std::string& policy, double rate, double hours) {
  auto plant = core::load_plant_config(std::string(MHM_SOURCE_DIR) + "/launch/plant.yaml");
  auto w = sim::load_workload(std::string(MHM_SOURCE_DIR) + "/sim/workloads/" + workload + ".yaml");
  auto s = sim::make_setup(std::get<core::PlantConfig>(plant), std::get<sim::Workload>(w), policy, rate, hours, 1);
  return std::get<sim::SimSetup>(std::move(s));
}

void BM_Simulate(benchmark::State& state, const char* workload, const char* policy, double rate, double hours) {
  const sim::SimSetup s = setup(workload, policy, rate, hours);
  std::uint64_t events = 0;
  double sim_hours = 0;
  for (auto _ : state) {
    const sim::SimResult r = sim::Simulation(s).run();
    events += r.events;
    sim_hours += r.sim_hours;
  }
  state.counters["events_per_s"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
  state.counters["sim_h_per_s"] = benchmark::Counter(sim_hours, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Simulate, kiosk_spt_20, "kiosk", "spt", 20.0, 2.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, kiosk_fifo_20, "kiosk", "fifo", 20.0, 2.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, library_spt_0_4, "library", "spt", 0.4, 24.0)->Unit(benchmark::kMillisecond);

}  // namespace
