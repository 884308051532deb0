// mhm_loadgen, the real binary, against the whole plant (23 processes over
// loopback UDP on a domain of the test's own). A few plant minutes of kiosk
// customers end in the summary the issue asks for ("what it saw: served,
// abandoned, mean and p99 wait"), with counts that add up, from the
// workload's people at the workload's posts; a run as long as a year makes
// its first request at once, because arrivals are drawn as the run goes
// rather than all before the first request; and a run without an end,
// stopped by SIGTERM or SIGINT, still ends in its summary and exit 0.

#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plant_fixture.hpp"

namespace mhm::testing {
namespace {

using namespace std::chrono_literals;

// Both runs at the plant's time scale: 24 wall seconds are 4 plant minutes.
constexpr double kTimeScale = 10.0;
constexpr double kRunS = 24.0;
const std::string kKiosk = MHM_SOURCE_DIR "/sim/workloads/kiosk.yaml";

constexpr int kKioskPosts = 200;  // the kiosk workload's headphones
constexpr int kKioskPopulation = 400;

// The plant the kiosk workload runs on: its posts (mhm_launch --workload
// would pass them as --posts; here the test's plant file has them).
PlantOptions kiosk_plant() {
  PlantOptions options;
  options.time_scale = kTimeScale;
  options.edit_config = [](YAML::Node& plant) { plant["posts"] = kKioskPosts; };
  return options;
}

// Without a duration the run lasts until it is stopped.
std::vector<std::string> loadgen_args(const Plant& plant, const std::optional<std::string>& duration_s) {
  std::ostringstream scale;
  scale << kTimeScale;
  // 12 a minute is half what the kiosk's grippers can serve: requests are
  // served, and a few wait long.
  std::vector<std::string> args{"--domain",     std::to_string(plant.domain()),
                                "--transport",  "udp",
                                "--time-scale", scale.str(),
                                "--rate",       "12",
                                "--seed",       "3",
                                "--workload",   kKiosk};
  if (duration_s) args.insert(args.end(), {"--duration", *duration_s});
  return args;
}

// What the test's own client hears of the loadgen's requests.
class Heard {
 public:
  explicit Heard(Plant& plant) : plant_(plant) {
    plant.client().on_status([this](const wire::RequestStatus& s) {
      std::lock_guard lock(mutex_);
      users_.insert(s.user().to_string());
      posts_.insert(s.post());
      const auto state = static_cast<core::RequestState>(s.state());
      latest_[s.id()] = {s.user().to_string(), state};
      if (state == core::RequestState::Playing) playing_.insert(s.id());
      changed_.notify_all();
    });
  }
  // Gone before the plant: its client stops calling us.
  ~Heard() { plant_.client().on_status(nullptr); }
  Heard(const Heard&) = delete;
  Heard& operator=(const Heard&) = delete;
  bool wait_playing(std::size_t n, std::chrono::seconds within) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, within, [&] { return playing_.size() >= n; });
  }
  std::set<std::string> users() {
    std::lock_guard lock(mutex_);
    return users_;
  }
  std::set<int> posts() {
    std::lock_guard lock(mutex_);
    return posts_;
  }
  std::size_t requests() {
    std::lock_guard lock(mutex_);
    return latest_.size();
  }
  // Every request heard of has ended.
  bool wait_all_ended(std::chrono::seconds within) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, within, [&] {
      return std::all_of(latest_.begin(), latest_.end(), [](const auto& r) { return core::is_final(r.second.state); });
    });
  }
  std::size_t playing() {
    std::lock_guard lock(mutex_);
    return playing_.size();
  }
  // Every request heard of, with its user and latest state: for a failure.
  std::string describe() {
    std::lock_guard lock(mutex_);
    std::ostringstream out;
    for (const auto& [id, r] : latest_)
      out << "  request " << id << ": " << r.user << " " << core::to_string(r.state) << "\n";
    return out.str();
  }

 private:
  Plant& plant_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<std::string> users_;
  std::set<int> posts_;
  std::set<std::uint64_t> playing_;  // ever heard playing
  struct Latest {
    std::string user;
    core::RequestState state;
  };
  std::map<std::uint64_t, Latest> latest_;  // every request heard of
};

// Resident memory of a process, MB (-1 once it is gone).
double rss_mb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    std::istringstream in(line);
    std::string key;
    double kb = -1;
    in >> key >> kb;
    if (key == "VmRSS:") return kb / 1024.0;
  }
  return -1;
}

// The two lines of the text summary, as mhm_loadgen prints them.
struct Summary {
  std::uint64_t requests{0}, served{0}, abandoned{0}, rejected{0}, failed{0}, cut_off{0}, no_free_post{0};
  double wait_mean_s{-1}, wait_p50_s{-1}, wait_p99_s{-1}, wait_max_s{-1};
};

std::optional<Summary> parse_summary(const std::string& out) {
  static const std::regex counts(
      R"(mhm_loadgen: requests (\d+), served (\d+), abandoned (\d+), rejected (\d+)(?: \{[^}]*\})?, )"
      R"(failed (\d+), cut off at the end (\d+), no free post (\d+)\n)");
  static const std::regex waits(
      R"(mhm_loadgen: wait mean (\S+) s, p50 (\S+) s, p99 (\S+) s, max (\S+) s \(plant time\)\n)");
  std::smatch c, w;
  if (!std::regex_search(out, c, counts) || !std::regex_search(out, w, waits)) return std::nullopt;
  const auto n = [&](int i) { return std::stoull(c[i].str()); };
  const auto x = [&](int i) { return std::stod(w[i].str()); };
  return Summary{n(1), n(2), n(3), n(4), n(5), n(6), n(7), x(1), x(2), x(3), x(4)};
}

// The counts of a summary add up: a user who got no post or was refused has
// no request; the others were accepted, and each ends at most one way.
void expect_counts_add_up(const Summary& s) {
  ASSERT_LE(s.rejected + s.no_free_post, s.requests);
  const std::uint64_t accepted_at_most = s.requests - s.rejected - s.no_free_post;
  EXPECT_LE(s.served, accepted_at_most);
  EXPECT_LE(s.abandoned + s.failed + s.cut_off, accepted_at_most);
  EXPECT_LE(s.wait_p50_s, s.wait_p99_s);
  EXPECT_LE(s.wait_p99_s, s.wait_max_s);
  EXPECT_LE(s.wait_mean_s, s.wait_max_s);
}

TEST(Loadgen, AFewPlantMinutesEndInASummaryOfWhatItSaw) {
  Plant plant("Loadgen.Summary", kiosk_plant());
  ASSERT_EQ(plant.start(), "");
  Heard heard(plant);
  auto args = loadgen_args(plant, std::to_string(static_cast<int>(kRunS)));
  args.insert(args.end(), {"--config", plant.dir() + "/plant.yaml"});
  // The run, then up to 5 s for the cut-off users' ends, on a slow machine.
  const auto r = run_command(MHM_LOADGEN_BIN, args, plant.dir(), 120s);
  std::cout << r.out;
  ASSERT_EQ(r.code, 0) << "stderr: " << r.err;
  const auto s = parse_summary(r.out);
  ASSERT_TRUE(s.has_value()) << "no summary in:\n" << r.out;
  RecordProperty("served", std::to_string(s->served));
  RecordProperty("wait_p99_s", std::to_string(s->wait_p99_s));

  // 12 a minute for 4 plant minutes: about 48 users, most of them served.
  EXPECT_GT(s->requests, 10u);
  EXPECT_GT(s->served, 0u);
  expect_counts_add_up(*s);
  // Waits are of the served, in plant seconds: positive (a disc must at
  // least be fetched and loaded) and no longer than the run.
  EXPECT_GT(s->wait_mean_s, 0.0);
  EXPECT_LE(s->wait_max_s, kRunS * kTimeScale);
  // The workload's people: members of its population of 400 (or its few
  // regulars and over-requesting users), not a new name per arrival.
  const std::regex person(R"(u(\d+)|regular\d+-\d+|greedy\d+)");
  for (const auto& user : heard.users()) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(user, m, person)) << user;
    if (m[1].matched) {
      EXPECT_LT(std::stoi(m[1].str()), kKioskPopulation) << user;
    }
  }
  // At the workload's posts: a free post is taken least recently freed
  // first, so past 30 requests the plant file's 30 posts would not do.
  const auto posts = heard.posts();
  ASSERT_FALSE(posts.empty());
  EXPECT_LT(*posts.rbegin(), kKioskPosts);
  if (heard.requests() > 30) {
    EXPECT_GE(*posts.rbegin(), 30) << heard.requests() << " requests";
  }
  // What it saw is what the manager did: it served at least those.
  const auto snapshot = plant.fresh_snapshot();
  ASSERT_TRUE(snapshot.has_value());
  EXPECT_GE(snapshot->served(), s->served);
}

// A workload with hints: the loadgen sends them over DDS (mhm/hint) before
// their requests, and the manager admits them.
TEST(Loadgen, SendsTheWorkloadsHintsOverDds) {
  Plant plant("Loadgen.Hints", kiosk_plant());
  ASSERT_EQ(plant.start(), "");
  auto args = loadgen_args(plant, std::to_string(static_cast<int>(kRunS)));
  *std::next(std::find(args.begin(), args.end(), "--workload")) = MHM_SOURCE_DIR "/sim/workloads/kiosk_hints.yaml";
  args.insert(args.end(), {"--config", plant.dir() + "/plant.yaml", "--json"});
  const auto r = run_command(MHM_LOADGEN_BIN, args, plant.dir(), 120s);
  ASSERT_EQ(r.code, 0) << "stderr: " << r.err;
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  // 12 a minute for 4 plant minutes, half of them hinted: about 24 hints.
  const auto hints = summary.at("hints").get<std::uint64_t>();
  EXPECT_GT(hints, 5u) << r.out;
  std::uint64_t refused = 0;
  for (const auto& [reason, n] : summary.at("hints_refused").items()) refused += n.get<std::uint64_t>();
  EXPECT_LT(refused, hints) << r.out;
  EXPECT_GT(summary.at("served").get<std::uint64_t>(), 0u) << r.out;
}

TEST(Loadgen, AYearLongRunMakesItsFirstRequestAtOnce) {
  Plant plant("Loadgen.Year", kiosk_plant());
  ASSERT_EQ(plant.start(), "");
  std::mutex mutex;
  std::condition_variable changed;
  std::uint64_t statuses = 0;
  plant.client().on_status([&](const wire::RequestStatus&) {
    std::lock_guard lock(mutex);
    ++statuses;
    changed.notify_all();
  });
  const auto seen = [&](std::uint64_t n) {
    std::lock_guard lock(mutex);
    return statuses >= n;
  };

  // A year of wall time, ten years of plant time: some 63 million arrivals.
  // No --config: the plant's size (its 200 posts too) comes from the
  // manager's snapshot.
  const auto launched = Clock::now();
  const pid_t pid = plant.processes().start("loadgen", MHM_LOADGEN_BIN, loadgen_args(plant, "31536000"));
  // Generous for a noisy machine: the loadgen's own discovery of the
  // manager takes most of it; a mean gap between arrivals is 0.5 s wall.
  // A loadgen that drew the whole trace first would grow by gigabytes
  // meanwhile: it is stopped before it takes the machine down.
  const auto deadline = launched + 30s;
  double peak_mb = 0.0;
  while (!seen(1) && Clock::now() < deadline && plant.processes().running("loadgen")) {
    peak_mb = std::max(peak_mb, rss_mb(pid));
    ASSERT_LT(peak_mb, 1024.0) << "mhm_loadgen is drawing its whole run before its first request";
    std::unique_lock lock(mutex);
    changed.wait_for(lock, 50ms);
  }
  const double first_s = std::chrono::duration<double>(Clock::now() - launched).count();
  ASSERT_TRUE(seen(1)) << "no request within " << first_s << " s; mhm_loadgen's log:\n"
                       << read_text(plant.processes().log_path("loadgen"));
  std::cout << "[ loadgen  ] first request status " << first_s << " s after launch\n";
  RecordProperty("first_request_s", std::to_string(first_s));

  // And it goes on: more users come, in memory the size of those in flight.
  std::this_thread::sleep_for(5s);
  EXPECT_TRUE(plant.processes().running("loadgen")) << read_text(plant.processes().log_path("loadgen"));
  EXPECT_TRUE(seen(5));
  const double rss = rss_mb(pid);
  std::cout << "[ loadgen  ] resident " << rss << " MB\n";
  RecordProperty("loadgen_rss_mb", std::to_string(rss));
  EXPECT_LT(rss, 200.0);

  // Stopped before the manager, as mhm_launch stops it: its users' stops
  // need a manager to answer them. Stopped with the whole group instead, it
  // would wait its finishing bound for a manager already gone.
  plant.processes().signal("loadgen", SIGTERM);
  const auto exit = plant.processes().wait_exit("loadgen", 20s);
  ASSERT_TRUE(exit.has_value()) << read_text(plant.processes().log_path("loadgen"));
  EXPECT_EQ(exit->code, 0) << read_text(plant.processes().log_path("loadgen"));
}

// mhm_launch stops its loadgen with SIGTERM, a terminal with SIGINT: either
// ends an open-ended run as its duration would, with the summary of what it
// saw (text, or --json) and exit 0. Two runs on one plant, one per signal.
TEST(Loadgen, ASignalMidRunEndsInTheSummaryOfWhatItSaw) {
  Plant plant("Loadgen.Signal", kiosk_plant());
  ASSERT_EQ(plant.start(), "");
  Heard heard(plant);
  for (const int sig : {SIGTERM, SIGINT}) {
    const bool json = sig == SIGINT;
    const std::string name = json ? "loadgen_sigint" : "loadgen_sigterm";
    auto args = loadgen_args(plant, std::nullopt);
    if (json) {
      args.push_back("--json");
      // Other people than the first run's: those it cut off may still be
      // ending at the manager (a user with a request open is refused), and
      // their attempts count against the flood limit.
      *std::next(std::find(args.begin(), args.end(), "--seed")) = "4";
    }
    const std::size_t before = heard.playing();
    plant.processes().start(name, MHM_LOADGEN_BIN, args);
    // Mid-run: a few of its users are listening (ids are the manager's,
    // so the second run's are new ones).
    if (!heard.wait_playing(before + 3, 60s)) {
      // What it saw (its summary counts rejections by reason) and what the
      // test's client heard, before the plant goes.
      plant.processes().signal(name, SIGINT);
      plant.processes().wait_exit(name, 30s);
      FAIL() << "no 3 new plays within 60 s\n"
             << name << ":\n"
             << read_text(plant.processes().log_path(name)) << "heard:\n"
             << heard.describe() << "manager:\n"
             << read_text(plant.processes().log_path("manager"));
    }
    plant.processes().signal(name, sig);
    // Its finish is bounded (5 s for the cut-off users), then DDS goes.
    const auto exit = plant.processes().wait_exit(name, 30s);
    const std::string log = read_text(plant.processes().log_path(name));
    std::cout << log;
    ASSERT_TRUE(exit.has_value()) << "still running 30 s after " << ::strsignal(sig) << ":\n" << log;
    EXPECT_EQ(exit->signal, 0) << "killed by the signal instead of stopping:\n" << log;
    EXPECT_EQ(exit->code, 0) << log;
    // It leaves nothing open: a user it cut off as waiting whose disc was
    // just starting to play is stopped too (a cancel would be refused and
    // the disc play on, its post taken for good).
    EXPECT_TRUE(heard.wait_all_ended(30s)) << "requests left open:\n" << heard.describe();
    if (!json) {
      EXPECT_NE(log.find("mhm_loadgen: stopped by SIGTERM\n"), std::string::npos) << log;
      const auto s = parse_summary(log);
      ASSERT_TRUE(s.has_value()) << "no summary in:\n" << log;
      EXPECT_GE(s->served, 3u);
      EXPECT_GT(s->cut_off, 0u) << "users in flight at the signal are cut off";
      expect_counts_add_up(*s);
      continue;
    }
    // The JSON object is the line that starts with '{' (stderr shares the log).
    const auto at = log.find("\n{");
    ASSERT_NE(at, std::string::npos) << log;
    const auto s = nlohmann::json::parse(log.substr(at + 1, log.find('\n', at + 1) - at - 1));
    EXPECT_EQ(s["ended_by"], "SIGINT");
    EXPECT_GE(s["served"].get<std::uint64_t>(), 3u);
    EXPECT_LE(s["wait_p99_s"].get<double>(), s["wait_max_s"].get<double>());
  }
}

// A workload whose posts the plant does not have is refused before a
// request is made, saying how to start the plant (no plant needed).
TEST(Loadgen, AWorkloadWithMorePostsThanThePlantIsRefused) {
  const std::string dir = ::testing::TempDir();
  const auto r = run_command(
      MHM_LOADGEN_BIN,
      {"--domain", "231", "--config", MHM_SOURCE_DIR "/launch/plant.yaml", "--workload", kKiosk, "--duration", "1"},
      dir, 30s);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--posts 200"), std::string::npos) << r.err;
  const auto ok = run_command(MHM_LOADGEN_BIN,
                              {"--domain", "231", "--config", MHM_SOURCE_DIR "/launch/plant.yaml", "--posts", "200",
                               "--workload", kKiosk, "--duration", "1", "--timeout", "0.5"},
                              dir, 30s);
  EXPECT_EQ(ok.code, 0) << "with --posts the plant has them: it runs (and no manager answers)\n" << ok.out << ok.err;
}

}  // namespace
}  // namespace mhm::testing
