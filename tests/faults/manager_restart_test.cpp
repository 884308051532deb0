// mhm_manager SIGKILLed five times at random instants of a loaded run and
// restarted on its store each time: every accepted request ends
// done, cancelled or failed with a reason, none is served twice, and the
// store's disc locations equal the agents' truth at the end.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <thread>

#include "faults_support.hpp"
#include "mhm/store/store.hpp"

namespace mhm::testing {
namespace {

// From relaunch until the manager answers a request.
double restart_to_serving_s(Plant& plant) {
  const auto relaunched = Clock::now();
  plant.relaunch("manager");
  while (Clock::now() - relaunched < 20s) {
    auto answer = plant.client().call(clients::priority_request("probe", 1.0), 300ms);
    if (std::holds_alternative<wire::UserReply>(answer))
      return std::chrono::duration<double>(Clock::now() - relaunched).count();
  }
  return -1.0;
}

TEST(ManagerKilled, FiveTimesDuringALoadedRunNothingIsLost) {
  const std::string db =
      (std::filesystem::temp_directory_path() / ("mhm-faults-" + std::to_string(::getpid()) + ".db")).string();
  struct Cleanup {
    std::string db;
    ~Cleanup() {
      for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
    }
  } cleanup{db};
  PlantOptions options;
  options.manager_args = {"--db", db};
  // No housekeeping: at the end the plant is still, so the file and the
  // agents can be compared exactly.
  options.edit_config = [](YAML::Node& n) { n["housekeeper"]["enabled"] = false; };
  Plant plant(test_name(), options);
  ASSERT_EQ(plant.start(), "");
  StatusLog log;
  log.attach(plant.client());
  Listeners users(plant, 12, 20261213);

  std::mt19937 rng(::getpid());
  std::vector<double> kill_at;
  for (int k = 0; k < 5; ++k) kill_at.push_back(std::uniform_real_distribution<>(1.0, 4.0)(rng) + 5.0 * k);
  std::vector<double> restart_s;
  const auto t0 = Clock::now();
  std::size_t next = 0;
  while (Clock::now() - t0 < 27s) {
    users.act(true);
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    if (next < kill_at.size() && t >= kill_at[next]) {
      ++next;
      plant.processes().signal("manager", SIGKILL);
      ASSERT_TRUE(eventually([&] { return !plant.processes().running("manager"); }, 5s));
      restart_s.push_back(restart_to_serving_s(plant));
      ASSERT_GT(restart_s.back(), 0.0) << "the manager did not serve again; see "
                                       << plant.processes().log_path("manager");
    }
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(next, kill_at.size());
  ASSERT_TRUE(users.drain(40s)) << "requests still open after the drain:\n" << users.open_requests();
  const int done = expect_ended_properly(users.accepted(), plant.client(), log);
  EXPECT_GT(done, 5) << "the run served too little to mean anything";

  // Stop the manager cleanly, let anything in motion end, compare.
  std::this_thread::sleep_for(1s);
  plant.processes().signal("manager", SIGTERM);
  ASSERT_TRUE(eventually([&] { return !plant.processes().running("manager"); }, 10s));
  const core::PlantState truth = plant.agents_truth();
  auto opened = store::Store::open(db, plant.config());
  ASSERT_TRUE(std::holds_alternative<std::unique_ptr<store::Store>>(opened));
  const auto stored = std::get<std::unique_ptr<store::Store>>(opened)->disc_locations();
  int differences = 0;
  for (core::DiscId d = 0; d < truth.discs(); ++d) {
    if (stored[static_cast<std::size_t>(d)] == truth.where(d)) continue;
    ++differences;
    ADD_FAILURE() << "disc " << d << ": store " << core::to_string(stored[static_cast<std::size_t>(d)]) << ", agents "
                  << core::to_string(truth.where(d));
  }
  std::sort(restart_s.begin(), restart_s.end());
  std::cout << "[ figures  ] 5 manager kills: " << users.accepted().size() << " requests accepted, " << done
            << " done, 0 lost, " << differences << " disc differences; restart-to-serving s: min " << restart_s.front()
            << " median " << restart_s[restart_s.size() / 2] << " max " << restart_s.back() << "\n";
}

}  // namespace
}  // namespace mhm::testing
