// The plant's own interlocks never refuse the manager's commands: the
// simulator's no-refusal invariant, on the DDS plant. The loaded
// plant: every agent a process, mhm_manager on its store (--db), mhm_loadgen
// at 10 requests a plant minute for 40 wall seconds, time scale 50; with no
// fault, and with the manager SIGKILLed three times and restarted. A command
// carries its causes and the agent holds it until it has heard them
// (agent_loop.hpp), so no device refuses anything and no request fails.
//
// MHM_REFUSAL_RUNS runs of each (1 under label faults, 10 under label soak).

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "faults_support.hpp"

#ifndef MHM_REFUSAL_RUNS
#define MHM_REFUSAL_RUNS 1
#endif

namespace mhm::testing {
namespace {

namespace fs = std::filesystem;

constexpr double kTimeScale = 50.0;
constexpr int kLoadS = 40;
constexpr int kKills = 3;

struct RunResult {
  std::string error;                  // the run itself went wrong
  int refusals{0};                    // device refusals and failures logged by the agents
  std::vector<std::string> examples;  // the first few
  std::uint64_t requests{0}, served{0}, failed{0};
};

// The agents' own words for a command their device did not do: "refused
// <kind> <id>: why" (at begin) and "<kind> <id> failed: why" (at the end).
int count_refusals(const std::string& log_dir, std::vector<std::string>& examples) {
  static const std::regex refusal(R"((^|\] )(refused \w+ \d+: .*|\w+ \d+ failed: .*)$)");
  int n = 0;
  for (const auto& entry : fs::directory_iterator(log_dir)) {
    const std::string name = entry.path().stem().string();
    if (entry.path().extension() != ".log" || name == "manager" || name == "loadgen") continue;
    std::istringstream in(read_text(entry.path().string()));
    for (std::string line; std::getline(in, line);) {
      if (!std::regex_search(line, refusal)) continue;
      ++n;
      if (examples.size() < 8) examples.push_back(name + ": " + line);
    }
  }
  return n;
}

RunResult went_wrong(std::string why) {
  RunResult r;
  r.error = std::move(why);
  return r;
}

RunResult loaded_run(const std::string& name, int kills, unsigned seed) {
  const std::string db = (fs::temp_directory_path() / ("mhm-refusal-" + std::to_string(::getpid()) + ".db")).string();
  struct Cleanup {
    std::string db;
    ~Cleanup() {
      for (const char* ext : {"", "-wal", "-shm"}) fs::remove(db + ext);
    }
  } cleanup{db};
  PlantOptions options;
  options.time_scale = kTimeScale;
  options.manager_args = {"--db", db};
  Plant plant(name, options);
  RunResult result;
  if (auto err = plant.start(); !err.empty()) return went_wrong("plant did not start: " + err);

  std::ostringstream scale;
  scale << kTimeScale;
  const std::vector<std::string> args{"--domain",     std::to_string(plant.domain()),
                                      "--transport",  "udp",
                                      "--time-scale", scale.str(),
                                      "--rate",       "10",
                                      "--duration",   std::to_string(kLoadS),
                                      "--seed",       std::to_string(seed),
                                      "--config",     plant.dir() + "/plant.yaml",
                                      "--json"};
  CommandResult load;
  std::thread loadgen(
      [&] { load = run_command(MHM_LOADGEN_BIN, args, plant.dir(), std::chrono::seconds(kLoadS + 90)); });
  // Kills spread over the run: at 8, 18 and 28 s.
  const auto t0 = Clock::now();
  for (int k = 0; k < kills; ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::seconds(8 + 10 * k));
    plant.processes().signal("manager", SIGKILL);
    plant.processes().wait_exit("manager", 5s);
    plant.relaunch("manager");
  }
  loadgen.join();
  if (load.code != 0) return went_wrong("mhm_loadgen exited " + std::to_string(load.code) + ": " + load.err);
  try {
    const auto summary = nlohmann::json::parse(load.out);
    result.requests = summary.at("requests").get<std::uint64_t>();
    result.served = summary.at("served").get<std::uint64_t>();
    result.failed = summary.at("failed").get<std::uint64_t>();
  } catch (const std::exception& e) {
    return went_wrong(std::string("no summary from mhm_loadgen (") + e.what() + "): " + load.out);
  }
  result.refusals = count_refusals(plant.processes().log_dir(), result.examples);
  return result;
}

void expect_refusal_free(int kills) {
  int refusals = 0;
  std::uint64_t failed = 0, served = 0;
  for (int run = 0; run < MHM_REFUSAL_RUNS; ++run) {
    const RunResult r = loaded_run(test_name() + "." + std::to_string(run), kills, 14 + static_cast<unsigned>(run));
    ASSERT_EQ(r.error, "") << "run " << run;
    std::cout << "[ refusals ] run " << run << " (" << kills << " manager kills): " << r.requests << " requests, "
              << r.served << " served, " << r.failed << " failed, " << r.refusals << " device refusals\n";
    std::string examples;
    for (const auto& e : r.examples) examples += "  " + e + "\n";
    EXPECT_EQ(r.refusals, 0) << "run " << run << ":\n" << examples;
    EXPECT_EQ(r.failed, 0u) << "run " << run;
    EXPECT_GT(r.served, 0u) << "run " << run;
    refusals += r.refusals;
    failed += r.failed;
    served += r.served;
  }
  ::testing::Test::RecordProperty("runs", MHM_REFUSAL_RUNS);
  ::testing::Test::RecordProperty("refusals", refusals);
  ::testing::Test::RecordProperty("failed", static_cast<int>(failed));
  ::testing::Test::RecordProperty("served", static_cast<int>(served));
}

TEST(RefusalFree, ALoadedPlantRefusesNothing) { expect_refusal_free(0); }

TEST(RefusalFree, ThroughThreeManagerKillsNothingIsRefused) { expect_refusal_free(kKills); }

}  // namespace
}  // namespace mhm::testing
