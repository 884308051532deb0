// mhm_sim runs: reproducible from a seed, complete JSON, clear refusals.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mhm/sim/report.hpp"
#include "mhm/sim/simulation.hpp"
#include "mhm/sim/sweep.hpp"

namespace mhm::sim {
namespace {

const std::string kSrc = MHM_SOURCE_DIR;
const std::string kBin = MHM_SIM_BIN;

struct Output {
  int code;
  std::string out, err;
};

Output shell(const std::string& args) {
  const std::string base = std::filesystem::temp_directory_path() / ("mhm_sim_test_" + std::to_string(::getpid()));
  const int status = std::system((kBin + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  const auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    std::stringstream s;
    s << in.rdbuf();
    std::filesystem::remove(f);
    return s.str();
  };
  return {WEXITSTATUS(status), slurp(base + ".out"), slurp(base + ".err")};
}

const std::string kRunArgs = "run --config " + kSrc + "/launch/plant.yaml --workload " + kSrc +
                             "/sim/workloads/kiosk.yaml --policy spt --rate 25 --hours 0.5";

nlohmann::json without_wall(const std::string& text) {
  auto j = nlohmann::json::parse(text);
  j.erase("wall_s");
  return j;
}

TEST(Run, SameSeedSameBytesExceptWall) {
  const Output a = shell(kRunArgs + " --seed 7 --json");
  const Output b = shell(kRunArgs + " --seed 7 --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto strip = [](std::string s) {
    const auto at = s.find("\"wall_s\"");
    return s.substr(0, at) + s.substr(s.find('\n', at));
  };
  EXPECT_EQ(strip(a.out), strip(b.out));
  const Output c = shell(kRunArgs + " --seed 8 --json");
  EXPECT_NE(without_wall(a.out), without_wall(c.out));
}

TEST(Run, JsonHasEveryField) {
  const Output a = shell(kRunArgs + " --seed 1 --json");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  for (const char* k : {"policy", "rate_per_min", "requests", "served", "abandoned", "wait_mean_s", "wait_p50_s",
                        "wait_p95_s", "wait_p99_s", "wait_max_s", "gripper_utilization", "carousel_transfers",
                        "sim_hours", "wall_s", "wait_lower_bound_s", "offered_load", "rejected", "failed", "events"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["policy"], "spt");
  EXPECT_EQ(j["rate_per_min"], 25.0);
  EXPECT_EQ(j["gripper_utilization"].size(), 5u);
  EXPECT_EQ(j["offered_load"].size(), 5u);
  EXPECT_GT(j["served"].get<int>(), 100);
  EXPECT_LE(j["wait_p50_s"].get<double>(), j["wait_p95_s"].get<double>());
  EXPECT_LE(j["wait_p99_s"].get<double>(), j["wait_max_s"].get<double>());
  EXPECT_EQ(j["device_refusals"], 0);
}

TEST(Run, ReadableSummaryWithoutJson) {
  const Output a = shell(kRunArgs + " --seed 1");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("wait       mean"), std::string::npos) << a.out;
}

TEST(Run, BadArgumentsAndFilesAreRefusedClearly) {
  const std::string cfg = " --config " + kSrc + "/launch/plant.yaml";
  const std::string wl = " --workload " + kSrc + "/sim/workloads/kiosk.yaml";
  const std::filesystem::path bad = std::filesystem::temp_directory_path() / "mhm_sim_bad_workload.yaml";
  std::ofstream(bad) << "name: x\nrate_per_min: 2\nlistening: {distribution: constant, value_s: 1}\n"
                        "patience: {distribution: never}\nsurprise: 1\n";
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"run" + cfg + wl + " --policy nosuch", "unknown policy 'nosuch'"},
      {"run" + cfg + wl + " --rate -3", "--rate"},
      {"run" + cfg + " --workload /nonexistent.yaml", "/nonexistent.yaml"},
      {"run" + cfg + " --workload " + bad.string(), "surprise: unknown key"},
      {"run --config " + kSrc + "/sim/workloads/kiosk.yaml" + wl, "kiosk.yaml"},
      {"sweep" + cfg + wl + " --out /tmp/x", "--rates"},
      {"sweep" + cfg + wl + " --rates 1,2 --policies fifo,nosuch --out /tmp/mhm_sim_never", "nosuch"},
      {"fly", ""},
  };
  for (const auto& c : cases) {
    const Output o = shell(c.args);
    EXPECT_NE(o.code, 0) << c.args;
    EXPECT_NE(o.err.find(c.says), std::string::npos) << c.args << "\n" << o.err;
  }
  std::filesystem::remove(bad);
  EXPECT_FALSE(std::filesystem::exists("/tmp/mhm_sim_never"));
}

TEST(Sweep, WritesCsvAndPlot) {
  const auto dir = std::filesystem::temp_directory_path() / ("mhm_sweep_" + std::to_string(::getpid()));
  const Output o =
      shell("sweep --config " + kSrc + "/launch/plant.yaml --workload " + kSrc +
            "/sim/workloads/kiosk.yaml --policies fifo,spt --rates 10,30 --seeds 2 --hours 0.25 --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("8/8 runs"), std::string::npos) << "progress on the terminal";
  std::ifstream csv(dir / "results.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 8) << "one row per policy, rate and seed";
  EXPECT_GT(std::filesystem::file_size(dir / "wait_vs_rate.png"), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(Summary, ConfidenceIntervalOverSeeds) {
  std::vector<SimResult> runs(3);
  const double means[] = {10.0, 12.0, 14.0};
  for (int i = 0; i < 3; ++i) {
    runs[static_cast<std::size_t>(i)].policy = "fifo";
    runs[static_cast<std::size_t>(i)].rate_per_min = 5;
    runs[static_cast<std::size_t>(i)].wait.mean_s = means[i];
  }
  const auto points = summarize(runs);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_DOUBLE_EQ(points[0].wait_mean_s, 12.0);
  // sd 2, se 2/sqrt(3), t(2 dof) 4.303
  EXPECT_NEAR(points[0].wait_ci95_s, 4.303 * 2.0 / std::sqrt(3.0), 1e-9);
}

}  // namespace
}  // namespace mhm::sim
