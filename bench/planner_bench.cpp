// The planner's decision latency with 10, 100 and 1000 pending macro actions
// per column (goals: under 20 us at 100, under 200 us at 1000).
//  BM_HighLevelSelect: the high-level planner's choice alone (one column's
//    list, each estimate from the timing model at the predicted gripper level).
//  BM_ManagerPlay: a whole decision as the live system makes it: play() of one
//    more request into a manager whose every column already has N pending
//    macro actions, replanning included, then its cancel() to keep N.
#include <benchmark/benchmark.h>

#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/core/timing.hpp"

namespace {

using namespace mhm::core;

void BM_HighLevelSelect(benchmark::State& state, const char* policy) {
  const auto n = static_cast<int>(state.range(0));
  PlantConfig cfg;
  TimingModel timing(cfg);
  HighLevelPlanner planner(cfg.columns, make_policy(policy));
  for (int i = 0; i < n; ++i) {
    MacroAction m;
    m.id = static_cast<MacroId>(i + 1);
    m.column = 0;
    m.disc = static_cast<DiscId>((i * 37) % cfg.discs);
    m.created = i;
    m.priority = i % 10 == 0 ? 0.5 : 1.0;
    planner.add(m);
  }
  const int gripper_level = 40;
  const auto estimate = [&](const MacroAction& m) -> std::optional<double> {
    const int shelf = m.disc / cfg.columns;
    return to_seconds(timing.move(gripper_level, shelf) + timing.pick() + timing.move(shelf, 101) + timing.place());
  };
  for (auto _ : state) benchmark::DoNotOptimize(planner.select(0, estimate, 1'000'000));
  state.SetLabel(std::to_string(n) + " pending in the column");
}
BENCHMARK_CAPTURE(BM_HighLevelSelect, spt, "spt")->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK_CAPTURE(BM_HighLevelSelect, fifo, "fifo")->Arg(10)->Arg(100)->Arg(1000);

class Silent : public ManagerOutputs {
 public:
  void send(const Action&) override {}
  void publish(const RequestStatus&) override {}
};

void BM_ManagerPlay(benchmark::State& state, const char* policy) {
  const auto n = static_cast<int>(state.range(0));
  PlantConfig cfg;
  cfg.column.shelves = n + 20;
  cfg.column.player_levels = {n + 20, n + 21, n + 22};
  cfg.discs = cfg.columns * (n + 10);
  cfg.posts = cfg.discs;
  cfg.planner.policy = policy;
  cfg.housekeeper.enabled = false;
  cfg.users.max_requests_per_window = 1 << 30;
  Silent out;
  Manager manager(cfg, out, 0);
  // Nothing ever reports, so after the first delivery of each column every
  // request waits as a pending macro action.
  for (DiscId d = 0; d < cfg.columns * (n + 1); ++d) (void)manager.play(PlayRequest{"u" + std::to_string(d), d, d}, 0);
  const DiscId extra = cfg.discs - 1;
  TimeUs now = 1;
  for (auto _ : state) {
    auto r = manager.play(PlayRequest{"bench", extra, extra}, now);
    if (auto* id = std::get_if<RequestId>(&r)) (void)manager.cancel(*id, now);
    ++now;
  }
  state.SetLabel(std::to_string(manager.snapshot().pending_macros / static_cast<std::size_t>(cfg.columns)) +
                 " pending per column; play + cancel");
}
BENCHMARK_CAPTURE(BM_ManagerPlay, spt, "spt")->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ManagerPlay, fifo, "fifo")->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
