// Overload: ten simulated hours at twice the plant's capacity, in
// mhm_sim (the same manager core, virtual time). The queue stays bounded
// (what cannot be queued is shed with a reason), memory does not grow with
// the length of the run, and every accepted request is accounted for.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct SimRun {
  nlohmann::json result;
  long max_rss_kb{0};
};

SimRun run_sim(double hours, double rate_per_min) {
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("mhm-overload-" + std::to_string(::getpid()) + "-" + std::to_string(hours) + ".json"))
                              .string();
  const std::string h = std::to_string(hours);
  const std::string r = std::to_string(rate_per_min);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout)) _exit(126);
    execl(MHM_SIM_BIN, MHM_SIM_BIN, "run", "--config", MHM_SOURCE_DIR "/launch/plant.yaml", "--workload",
          MHM_SOURCE_DIR "/sim/workloads/kiosk.yaml", "--hours", h.c_str(), "--rate", r.c_str(), "--seed", "5",
          "--json", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  SimRun run;
  run.max_rss_kb = usage.ru_maxrss;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "mhm_sim failed";
  std::ifstream in(out);
  try {
    in >> run.result;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "mhm_sim output is not JSON: " << e.what();
  }
  std::filesystem::remove(out);
  return run;
}

std::uint64_t n(const nlohmann::json& j, const char* key) { return j.value(key, std::uint64_t{0}); }

TEST(Overload, TenHoursAtTwiceCapacityStayBoundedAndLoseNothing) {
  // The capacity: what the plant serves per minute when it never runs dry.
  const SimRun saturated = run_sim(1.0, 300.0);
  const double capacity_per_min = static_cast<double>(n(saturated.result, "served")) / 60.0;
  ASSERT_GT(capacity_per_min, 1.0);
  const double rate = 2.0 * capacity_per_min;

  const SimRun short_run = run_sim(2.0, rate);
  const SimRun long_run = run_sim(10.0, rate);
  const auto& j = long_run.result;
  EXPECT_GE(j.value("sim_hours", 0.0), 10.0);
  // Every arrival is accepted or refused with a reason (or finds no free post).
  EXPECT_EQ(n(j, "requests"), n(j, "accepted") + n(j, "rejected") + n(j, "no_post"));
  // Every accepted request is served, abandoned by its user, failed, or still waiting at the end.
  EXPECT_EQ(n(j, "accepted"), n(j, "served") + n(j, "abandoned") + n(j, "failed") + n(j, "unfinished"));
  EXPECT_EQ(n(j, "failed"), 0u);
  EXPECT_EQ(n(j, "device_refusals"), 0u) << "the planner commanded something impossible";
  // Bounded: what still waits at the end is at most one request per post.
  EXPECT_LE(n(j, "unfinished"), 200u);
  EXPECT_GT(n(j, "abandoned") + n(j, "no_post") + n(j, "rejected"), 0u) << "twice the capacity must shed";
  // Memory: five times the run, not five times the memory.
  EXPECT_LT(long_run.max_rss_kb, short_run.max_rss_kb * 3 / 2 + 20 * 1024)
      << "2 h: " << short_run.max_rss_kb << " kB, 10 h: " << long_run.max_rss_kb << " kB";
  std::cout << "[ figures  ] capacity " << capacity_per_min << "/min; 10 h at " << rate << "/min: requests "
            << n(j, "requests") << ", accepted " << n(j, "accepted") << ", served " << n(j, "served") << ", abandoned "
            << n(j, "abandoned") << ", no post " << n(j, "no_post") << ", rejected " << n(j, "rejected")
            << ", unfinished " << n(j, "unfinished") << ", failed " << n(j, "failed") << "; peak RSS 2 h "
            << short_run.max_rss_kb << " kB, 10 h " << long_run.max_rss_kb << " kB; wall " << j.value("wall_s", 0.0)
            << " s\n";
}

}  // namespace
