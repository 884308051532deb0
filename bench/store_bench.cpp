// The store's share of a dispatch: one Manager call as one
// SQLite transaction (WAL, synchronous=NORMAL) on a real file, as
// mhm_manager --db runs it, against the same call without a store.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "mhm/core/manager.hpp"
#include "mhm/store/store.hpp"
#include "mhm/store/store_outputs.hpp"

namespace {

using namespace mhm::core;

class Silent : public ManagerOutputs {
 public:
  void send(const Action&) override {}
  void publish(const RequestStatus&) override {}
};

// A play of a new user, post and disc each time (one per post: nothing
// reports, so a post stays taken): 1 if accepted.
int play(Manager& manager, const PlantConfig& cfg, int i, TimeUs now) {
  const auto r = manager.play(PlayRequest{"u" + std::to_string(i), i % cfg.posts, (i * 7) % cfg.discs}, now);
  return std::holds_alternative<RequestId>(r) ? 1 : 0;
}

void BM_PlayInAStoreTransaction(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mhm-bench-" + std::to_string(::getpid()) + ".db")).string();
  PlantConfig cfg;
  cfg.housekeeper.enabled = false;
  cfg.users.max_requests_per_window = 1 << 30;
  {
    auto opened = mhm::store::Store::open(path, cfg);
    auto& store = *std::get<std::unique_ptr<mhm::store::Store>>(opened);
    Silent inner;
    mhm::store::StoreOutputs out(inner, store);
    out.begin();
    Manager manager(cfg, out, 0);
    (void)out.end(manager, 0);
    int i = 0;
    int accepted = 0;
    for (auto _ : state) {
      (void)out.transact(manager, i + 1, [&] { accepted += play(manager, cfg, i, i + 1); });
      ++i;
    }
    state.SetLabel(std::to_string(accepted) + " of " + std::to_string(i) + " plays accepted");
  }
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}
BENCHMARK(BM_PlayInAStoreTransaction)->Iterations(30)->Repetitions(5)->Unit(benchmark::kMicrosecond);

void BM_PlayWithoutAStore(benchmark::State& state) {
  PlantConfig cfg;
  cfg.housekeeper.enabled = false;
  cfg.users.max_requests_per_window = 1 << 30;
  Silent out;
  Manager manager(cfg, out, 0);
  int i = 0;
  int accepted = 0;
  for (auto _ : state) {
    accepted += play(manager, cfg, i, i + 1);
    ++i;
  }
  state.SetLabel(std::to_string(accepted) + " of " + std::to_string(i) + " plays accepted");
}
BENCHMARK(BM_PlayWithoutAStore)->Iterations(30)->Repetitions(5)->Unit(benchmark::kMicrosecond);

}  // namespace
