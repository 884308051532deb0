// mhm_launch over loopback DDS, each test on its own domain: it starts every
// agent the plant implies, stops them all on SIGTERM, fails when a process
// cannot start or ends early, and leaves nothing behind, even when killed.
// With a load and no --load-duration, the load generator runs until the
// launch stops, and its summary is in the launch's output.
#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <gtest/gtest.h>

#include "eventually.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/qos.hpp"
#include "mhm/wire/topics.hpp"
#include "process_group.hpp"

namespace mhm {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
using testing::eventually;
using testing::read_text;

// Processes whose command line holds "--domain N": what a launch on N started.
int processes_on_domain(int domain) {
  int count = 0;
  DIR* proc = ::opendir("/proc");
  while (dirent* e = ::readdir(proc)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    std::ifstream f(std::string("/proc/") + e->d_name + "/cmdline");
    std::vector<std::string> args;
    for (std::string a; std::getline(f, a, '\0');) args.push_back(a);
    for (std::size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == "--domain" && args[i + 1] == std::to_string(domain)) ++count;
  }
  ::closedir(proc);
  return count;
}

// The launcher's notes of processes that did not end with exit code 0
// ("player/0 stopped (killed by signal 6 (Aborted))"), one a line.
std::string unclean_ends(const std::string& log_text) {
  static const std::regex note(R"(^mhm_launch +\| (\S+ (stopped|ended) \(.*\))$)");
  std::string out;
  std::istringstream in(log_text);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, note)) out += m[1].str() + "\n";
  }
  return out;
}

// mhm_launch in a process group of its own (tests/support); its output goes
// to `log`. A launch stopped by SIGTERM or SIGINT must stop every process
// it started with exit code 0 (the launcher names any other end): the test
// fails otherwise.
class Launch {
 public:
  Launch(const std::vector<std::string>& args, const std::string& log)
      : group_(fs::path(log).parent_path().string()), name_(fs::path(log).stem().string()), log_(log) {
    fs::remove(log);  // this run's log only
    group_.start(name_, MHM_LAUNCH_BIN, args);
  }
  ~Launch() {
    if (!stopped_ || !wait_exit(std::chrono::seconds(30))) return;  // a launcher left running fails in ProcessGroup
    const std::string unclean = unclean_ends(read_text(log_));
    EXPECT_EQ(unclean, "") << "processes of the launch did not end cleanly when stopped (" << log_ << ")";
  }
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;
  void signal(int sig) {
    if (sig == SIGTERM || sig == SIGINT) stopped_ = true;
    group_.signal(name_, sig);
  }
  // The exit code (128 + the signal when killed by one), if it ended within `within`.
  std::optional<int> wait_exit(std::chrono::milliseconds within) {
    const auto e = group_.wait_exit(name_, within);
    if (!e) return std::nullopt;
    return e->signal != 0 ? 128 + e->signal : e->code;
  }

 private:
  testing::ProcessGroup group_;
  std::string name_;
  std::string log_;
  bool stopped_{false};
};

std::vector<std::string> plant_args(int domain) {
  return {MHM_PLANT_YAML, "--domain", std::to_string(domain), "--time-scale", "50", "--no-manager"};
}

TEST(Launch, StartsEveryAgentAndStopsThemAllOnSigterm) {
  const int domain = 205;
  core::PlantConfig cfg = std::get<core::PlantConfig>(core::load_plant_config(MHM_PLANT_YAML));
  wire::NodeOptions o;
  o.domain = domain;
  auto node = std::move(std::get<std::unique_ptr<wire::Node>>(wire::Node::create(o)));
  auto statuses = node->reader<wire::AgentStatus>(
      wire::topics::kAgentStatus, wire::qos::agent_status_reader(wire::limits_for(cfg)), nullptr, wire::kEveryAgent);
  const auto t0 = Clock::now();
  Launch launch(plant_args(domain), "/tmp/mhm_launch_test_205.log");
  std::set<std::pair<int, int>> seen;
  ASSERT_TRUE(eventually(
      [&] {
        for (const auto& s : statuses.take()) seen.insert({s.kind(), s.index()});
        return static_cast<int>(seen.size()) == wire::agent_count(cfg);
      },
      15s))
      << "saw " << seen.size() << " of " << wire::agent_count(cfg) << " agents";
  const double discovered_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("all %zu agents started and discovered in %.2f s\n", seen.size(), discovered_s);
  EXPECT_EQ(processes_on_domain(domain), wire::agent_count(cfg) + 1);  // the agents and the launcher

  launch.signal(SIGTERM);
  EXPECT_EQ(launch.wait_exit(10s), 0);
  EXPECT_EQ(processes_on_domain(domain), 0);
}

TEST(Launch, FailsWhenABinaryCannotBeStarted) {
  const int domain = 206;
  auto args = plant_args(domain);
  args.insert(args.end(), {"--bin-dir", "/nonexistent"});
  Launch launch(args, "/tmp/mhm_launch_test_206.log");
  EXPECT_EQ(launch.wait_exit(10s), 1);
  EXPECT_EQ(processes_on_domain(domain), 0);
}

TEST(Launch, FailsWhenAProcessEndsWhileStarting) {
  const int domain = 207;
  // The real binaries, but a player that dies at once.
  const fs::path dir = fs::temp_directory_path() / "mhm_launch_test_bin_207";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path real = fs::path(MHM_LAUNCH_BIN).parent_path();
  for (const char* b : {"mhm_linear_element", "mhm_carousel", "mhm_switching_matrix"})
    fs::create_symlink(real / b, dir / b);
  {
    std::ofstream player(dir / "mhm_player");
    player << "#!/bin/sh\necho 'player refuses to start' >&2\nexit 3\n";
  }
  fs::permissions(dir / "mhm_player", fs::perms::owner_all);
  auto args = plant_args(domain);
  args.insert(args.end(), {"--bin-dir", dir.string()});
  Launch launch(args, "/tmp/mhm_launch_test_207.log");
  EXPECT_EQ(launch.wait_exit(15s), 1);
  EXPECT_EQ(processes_on_domain(domain), 0);
  std::ifstream log("/tmp/mhm_launch_test_207.log");
  std::string text;
  for (std::string line; std::getline(log, line);) text += line + "\n";
  EXPECT_NE(text.find("player refuses to start"), std::string::npos) << "its output, prefixed:\n" << text;
  EXPECT_NE(text.find("ended (exit code 3) while starting"), std::string::npos) << text;
  fs::remove_all(dir);
}

TEST(Launch, StopsTheLoadGeneratorFirstAndShowsItsSummary) {
  const int domain = 209;
  const std::string log = "/tmp/mhm_launch_test_209.log";
  // The launch truncates it only once started: a previous run's lines must
  // not pass for this one's.
  fs::remove(log);
  // The whole plant and an open-ended load: the launch's default.
  Launch launch({MHM_PLANT_YAML, "--domain", std::to_string(domain), "--time-scale", "10", "--load", "12"}, log);
  // Not a terminal: a "summary" line every 5 s once it changed. A user
  // served shows the load is on.
  const std::regex served(R"(summary +\| .*served [1-9])");
  ASSERT_TRUE(eventually([&] { return std::regex_search(read_text(log), served); }, 60s)) << read_text(log);
  launch.signal(SIGTERM);
  EXPECT_EQ(launch.wait_exit(30s), 0) << read_text(log);
  const std::string text = read_text(log);
  const auto summary = text.find("loadgen           | mhm_loadgen: requests ");
  ASSERT_NE(summary, std::string::npos) << "no loadgen summary in:\n" << text;
  EXPECT_NE(text.find("loadgen           | mhm_loadgen: wait mean "), std::string::npos) << text;
  EXPECT_NE(text.find("loadgen           | mhm_loadgen: stopped by SIGTERM"), std::string::npos) << text;
  // Stopped first: the manager was still there for its cancels.
  const auto manager_stopping = text.find("signal 15: stopping");
  ASSERT_NE(manager_stopping, std::string::npos) << text;
  EXPECT_LT(summary, manager_stopping) << text;
  EXPECT_EQ(text.find("loadgen stopped ("), std::string::npos) << "it exits 0 on SIGTERM:\n" << text;
  EXPECT_EQ(processes_on_domain(domain), 0);
}

TEST(Launch, NothingOutlivesAKilledLauncher) {
  const int domain = 208;
  Launch launch(plant_args(domain), "/tmp/mhm_launch_test_208.log");
  ASSERT_TRUE(eventually([&] { return processes_on_domain(domain) >= 23; }, 10s));
  launch.signal(SIGKILL);
  launch.wait_exit(2s);
  EXPECT_TRUE(eventually([&] { return processes_on_domain(domain) == 0; }, 3s))
      << processes_on_domain(domain) << " processes left";
}

}  // namespace
}  // namespace mhm

namespace mhm::testing {
namespace {

// mhmctl on `domain`: its exit code and output.
CommandResult mhmctl(int domain, const std::vector<std::string>& args) {
  static const std::string scratch = [] {
    const auto dir = fs::temp_directory_path() / ("mhm_launch_test_ctl_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir.string();
  }();
  std::vector<std::string> all{"--domain", std::to_string(domain)};
  all.insert(all.end(), args.begin(), args.end());
  return run_mhmctl(all, scratch, 90s);
}

TEST(Launch, WithAStateDirTheNextLaunchResumesTheLibraryAsItWas) {
  const int domain = 210;
  const fs::path dir = fs::temp_directory_path() / "mhm_launch_test_state_210";
  fs::remove_all(dir);
  const std::vector<std::string> args{MHM_PLANT_YAML, "--domain",  std::to_string(domain), "--time-scale", "50",
                                      "--state-dir",  dir.string()};
  std::string where_before;
  {
    Launch launch(args, "/tmp/mhm_launch_test_210a.log");
    ASSERT_TRUE(eventually(
        [&] { return mhmctl(domain, {"status"}).out.find("out of service: none") != std::string::npos; }, 30s))
        << read_text("/tmp/mhm_launch_test_210a.log");
    const auto played = mhmctl(domain, {"play", "--user", "ana", "--post", "3", "--disc", "117", "--wait", "60"});
    ASSERT_EQ(played.code, 0) << played.out << played.err;
    where_before = mhmctl(domain, {"where", "--disc", "117"}).out;
    ASSERT_NE(where_before.find("player"), std::string::npos) << where_before;
    launch.signal(SIGTERM);  // stopped while the disc plays
    ASSERT_EQ(launch.wait_exit(30s), 0) << read_text("/tmp/mhm_launch_test_210a.log");
    // The manager with its store takes the signal on its own thread (not by
    // the default action), and ends with exit code 0 like every process
    // (checked when `launch` goes).
    const std::string text = read_text("/tmp/mhm_launch_test_210a.log");
    EXPECT_NE(text.find("signal 15: stopping"), std::string::npos) << text;
  }
  EXPECT_TRUE(fs::exists(dir / "mhm.db"));
  EXPECT_TRUE(fs::exists(dir / "linear_element_0.state"));
  EXPECT_TRUE(fs::exists(dir / "switching_matrix.state"));
  {
    Launch launch(args, "/tmp/mhm_launch_test_210b.log");
    ASSERT_TRUE(eventually(
        [&] {
          return mhmctl(domain, {"where", "--disc", "117"}).out == where_before;
        },
        30s))
        << "the disc is not where the last launch left it: " << mhmctl(domain, {"where", "--disc", "117"}).out
        << read_text("/tmp/mhm_launch_test_210b.log");
    EXPECT_NE(read_text("/tmp/mhm_launch_test_210b.log").find("restarting with 1 request(s) in progress"),
              std::string::npos);
    // The listener of the last launch is still there: she stops, the disc goes home.
    const auto stopped = mhmctl(domain, {"stop", "--user", "ana"});
    EXPECT_EQ(stopped.code, 0) << stopped.out << stopped.err;
    launch.signal(SIGTERM);
    EXPECT_EQ(launch.wait_exit(30s), 0);
  }
  EXPECT_EQ(processes_on_domain(domain), 0);
  fs::remove_all(dir);
}

// The console of a plant as `.ci/plant` runs it (time scale 5, a load of 6
// a minute): no alarm while the agents come up, no line per action, plant
// time since the start on the manager's notes, and so few lines that a 90 s
// run prints fewer than 100. The start's lines are counted as they are; the
// rest of 90 s at the rate of the steady part; the stop's lines as they are.
TEST(Launch, TheConsoleShowsStateChangesNotTraffic) {
  const int domain = 211;
  const std::string log = "/tmp/mhm_launch_test_211.log";
  fs::remove(log);
  const auto lines_of = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  };
  Launch launch({MHM_PLANT_YAML, "--domain", std::to_string(domain), "--time-scale", "5", "--load", "6"}, log);
  const std::regex in_service(
      R"(^manager +\| \[[^\]]+\] \[info\] \+\d{2,}:\d{2}:\d{2}\.\d every agent in service \(22\)$)");
  const auto started = Clock::now();
  ASSERT_TRUE(eventually(
      [&] {
        for (const auto& l : lines_of(read_text(log)))
          if (std::regex_search(l, in_service)) return true;
        return false;
      },
      60s))
      << read_text(log);
  const std::size_t start_lines = lines_of(read_text(log)).size();
  const auto steady_from = Clock::now();

  // The operator's view meanwhile: every part, and the JSON as scripts know it.
  const auto status = mhmctl(domain, {"status"});
  ASSERT_EQ(status.code, 0) << status.err;
  for (const char* part : {"out of service: none", "\ncolumns ", "\ncarousel ", "\nplayers ", "\nqueue head"})
    EXPECT_NE(status.out.find(part), std::string::npos) << "no \"" << part << "\" in:\n" << status.out;
  const auto json = mhmctl(domain, {"status", "--json"});
  ASSERT_EQ(json.code, 0) << json.err;
  for (const char* key : {"\"time_s\":", "\"queued\":", "\"playing\":", "\"served\":", "\"ended\":", "\"wait_mean_s\":",
                          "\"net_actions\":", "\"in_flight\":", "\"out_of_service\":[]",
                          "\"request_to_command\":", "\"report_to_command\":", "\"discs\":480"})
    EXPECT_NE(json.out.find(key), std::string::npos) << key << " not in " << json.out;

  // Served under load: actions ran, and their ends were not printed.
  const std::regex served(R"(summary +\| .*served [1-9])");
  ASSERT_TRUE(eventually([&] { return std::regex_search(read_text(log), served); }, 60s)) << read_text(log);
  std::this_thread::sleep_for(std::chrono::seconds(20));
  const std::size_t steady_lines = lines_of(read_text(log)).size() - start_lines;
  const double steady_s = std::chrono::duration<double>(Clock::now() - steady_from).count();
  const double start_s = std::chrono::duration<double>(steady_from - started).count();
  const std::string running = read_text(log);
  launch.signal(SIGTERM);
  ASSERT_EQ(launch.wait_exit(30s), 0) << read_text(log);
  const auto all = lines_of(read_text(log));
  const std::size_t stop_lines = all.size() - lines_of(running).size();

  const std::regex action_end(R"(\| \S+ \d+ done$)");
  const std::regex alarm(R"(is gone|out of service)");
  const std::regex old_stamp(R"(\] \[\d+\.\d{3}\] )");
  // The stop included: the manager stops before the agents, so their stop is no alarm.
  for (const auto& l : all) {
    EXPECT_FALSE(std::regex_search(l, action_end)) << "a line per action: " << l;
    EXPECT_FALSE(std::regex_search(l, alarm)) << "an alarm on a clean launch: " << l;
    EXPECT_FALSE(std::regex_search(l, old_stamp)) << "an absolute plant-time stamp: " << l;
  }
  const double rate = static_cast<double>(steady_lines) / steady_s;
  const double in_90_s = static_cast<double>(start_lines + stop_lines) + rate * std::max(0.0, 90.0 - start_s);
  std::printf(
      "console: %zu lines to every agent in service (%.1f s), %.2f lines/s after, %zu at the stop: "
      "%.0f in 90 s\n",
      start_lines, start_s, rate, stop_lines, in_90_s);
  EXPECT_LT(in_90_s, 100.0) << read_text(log);
  EXPECT_EQ(processes_on_domain(domain), 0);
}

// The participants of another process that appear and say goodbye
// (REMOVED_PARTICIPANT: a participant deleted), as Fast DDS reports them.
class Goodbyes : public wire::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(wire::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::DISCOVERED_PARTICIPANT) ++discovered_;
    if (info.status == Status::REMOVED_PARTICIPANT) said_goodbye_.push_back(info.info.m_participantName.to_string());
  }
  int discovered() {
    std::lock_guard<std::mutex> lock(mutex_);
    return discovered_;
  }
  std::vector<std::string> said_goodbye() {
    std::lock_guard<std::mutex> lock(mutex_);
    return said_goodbye_;
  }

 private:
  std::mutex mutex_;
  int discovered_{0};
  std::vector<std::string> said_goodbye_;
};

// A plant's stop says no goodbye, so no process takes one: taking one
// (removing the peer on a receive thread) races that peer's lease check and
// can abort the process in Fast DDS 2.9 (mhm/wire/node.hpp, exit_process).
// The peers are dropped by their leases instead, on each process's event
// thread, and every process ends with exit code 0 (checked by Launch).
TEST(Launch, AStopSaysNoGoodbyeThatCouldRaceALeaseCheck) {
  const int domain = 229;
  Goodbyes goodbyes;
  auto* factory = wire::dds::DomainParticipantFactory::get_instance();
  wire::dds::DomainParticipant* observer =
      factory->create_participant(domain, wire::dds::PARTICIPANT_QOS_DEFAULT, &goodbyes, wire::dds::StatusMask::none());
  ASSERT_NE(observer, nullptr);
  {
    Launch launch({MHM_PLANT_YAML, "--domain", std::to_string(domain), "--time-scale", "50"},
                  "/tmp/mhm_launch_test_229.log");
    core::PlantConfig cfg = std::get<core::PlantConfig>(core::load_plant_config(MHM_PLANT_YAML));
    const int processes = wire::agent_count(cfg) + 2;  // the manager and the launcher's summary reader
    ASSERT_TRUE(eventually([&] { return goodbyes.discovered() >= processes; }, 30s))
        << goodbyes.discovered() << " of " << processes << " participants discovered";
    // A client comes and goes while the plant runs: it says no goodbye either.
    EXPECT_EQ(mhmctl(domain, {"status"}).code, 0);
    launch.signal(SIGTERM);
    ASSERT_EQ(launch.wait_exit(30s), 0) << read_text("/tmp/mhm_launch_test_229.log");
  }
  std::this_thread::sleep_for(1s);  // a late goodbye would be in by now
  std::string names;
  for (const auto& n : goodbyes.said_goodbye()) names += " " + n;
  EXPECT_EQ(names, "") << "these participants were deleted (a goodbye each, to every process still running)";
  factory->delete_participant(observer);  // nobody left to hear its goodbye
}

}  // namespace
}  // namespace mhm::testing
