// The figures of docs/RESULTS.md "Over DDS", measured on the whole plant over
// loopback UDP: request -> first command and report -> next command
// latency (p50, p99), resident memory per process kind, and the time from
// launch until the plant is discovered and serving. A probe participant
// hears every request, command and report. Each latency runs from the
// moment the cause was written (its DDS source timestamp: the client's or
// the agent's write) to the moment the manager wrote the command: the hop
// into the manager, its queue, the core, the store's commit and the write.
// The hop out to the agent is measured on its own (command written ->
// heard by the probe): it is the transport's, and the probe's own
// scheduling would hide the manager's figure in it. All processes share
// the host's clock. The housekeeper is off so that every command follows
// from the probe's own requests; the manager runs with its store (--db), as
// deployed; when the test may (root), the manager and the agents run at
// real-time priority (--rt-priority), as docs/DEPLOY.md advises for a host
// they share.

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "mhm/wire/cli.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"
#include "plant_fixture.hpp"

namespace mhm::testing {
namespace {

using namespace std::chrono_literals;
namespace dds = eprosima::fastdds::dds;
using Wall = std::chrono::system_clock;

enum class Heard : std::uint8_t { Request, Command, Report };

struct Sample {
  Wall::time_point written;  // the writer's source timestamp
  Wall::time_point heard;    // arrival at the probe
  Heard kind;
};

template <class Time>  // Fast DDS's Time_t (SampleInfo::source_timestamp)
Wall::time_point wall_of(const Time& t) {
  return Wall::time_point(std::chrono::duration_cast<Wall::duration>(std::chrono::nanoseconds(t.to_ns())));
}

// Every request, command and report as it arrives, in one timeline.
class Timeline final : public dds::DataReaderListener {
 public:
  explicit Timeline(int domain) {
    wire::NodeOptions o;
    o.name = "it_probe";
    o.domain = domain;
    o.transport = wire::Transport::Udp;
    auto made = wire::Node::create(o);
    if (auto* err = std::get_if<wire::NodeError>(&made)) throw std::runtime_error(err->message);
    node_ = std::get<std::unique_ptr<wire::Node>>(std::move(made));
    node_->reader<wire::Command>(wire::topics::kCommand, wire::qos::stream_reader(), this, wire::kEveryAgent);
    node_->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), this, wire::kEveryAgent);
    // Requests come in their role's partition (role/kiosk, role/operator).
    node_->reader<wire::UserRequest>(wire::topics::kUserRequest, wire::qos::stream_reader(), this,
                                     {"role/kiosk", "role/operator"});
  }
  ~Timeline() override { node_.reset(); }

  void on_data_available(dds::DataReader* reader) override {
    const auto at = Wall::now();
    const std::string topic = reader->get_topicdescription()->get_name();
    if (topic == wire::topics::kCommand)
      take<wire::Command>(reader, at, Heard::Command);
    else if (topic == wire::topics::kReport)
      take<wire::Report>(reader, at, Heard::Report);
    else
      take<wire::UserRequest>(reader, at, Heard::Request);
  }
  // Waits until nothing has been heard for `quiet` (the plant is at rest).
  void wait_quiet(Wall::duration quiet, Wall::duration at_most) {
    const auto deadline = Wall::now() + at_most;
    while (Wall::now() < deadline) {
      {
        std::lock_guard lock(mutex_);
        if (samples_.empty() || Wall::now() - samples_.back().heard > quiet) return;
      }
      std::this_thread::sleep_for(20ms);
    }
  }
  // In the order they were written.
  std::vector<Sample> samples() {
    std::lock_guard lock(mutex_);
    auto copy = samples_;
    std::stable_sort(copy.begin(), copy.end(), [](auto& a, auto& b) { return a.written < b.written; });
    return copy;
  }

 private:
  template <class T>
  void take(dds::DataReader* reader, Wall::time_point at, Heard kind) {
    T sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      samples_.push_back({wall_of(info.source_timestamp), at, kind});
    }
  }
  std::unique_ptr<wire::Node> node_;
  std::mutex mutex_;
  std::vector<Sample> samples_;
};

double ms(Wall::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// From each sample of kind `from` to the command written right after it,
// when nothing else was written between and it came within `window`.
std::vector<double> next_command_after(const std::vector<Sample>& samples, Heard from, Wall::duration window) {
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    if (samples[i].kind != from || samples[i + 1].kind != Heard::Command) continue;
    const auto d = samples[i + 1].written - samples[i].written;
    if (d <= window) out.push_back(ms(d));
  }
  return out;
}

// The hop out: each command from its write to the probe.
std::vector<double> command_hops(const std::vector<Sample>& samples) {
  std::vector<double> out;
  for (const Sample& s : samples)
    if (s.kind == Heard::Command) out.push_back(ms(s.heard - s.written));
  return out;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[i];
}

// Resident memory (MB) of the test's children, by process name.
std::map<std::string, std::vector<double>> rss_by_kind() {
  std::map<std::string, std::vector<double>> out;
  DIR* proc = ::opendir("/proc");
  while (dirent* e = ::readdir(proc)) {
    const std::string pid = e->d_name;
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream status("/proc/" + pid + "/status");
    std::string line, name;
    long ppid = -1;
    double rss_kb = -1;
    while (std::getline(status, line)) {
      std::istringstream in(line);
      std::string key;
      in >> key;
      if (key == "Name:") in >> name;
      if (key == "PPid:") in >> ppid;
      if (key == "VmRSS:") in >> rss_kb;
    }
    if (ppid == ::getpid() && rss_kb >= 0) out[name].push_back(rss_kb / 1024.0);
  }
  ::closedir(proc);
  return out;
}

TEST(OverDds, LatencyMemoryAndDiscoveryOfTheWholePlant) {
  PlantOptions options;
  options.edit_config = [](YAML::Node& plant) { plant["housekeeper"]["enabled"] = false; };
  // As deployed: with its store, whose commit comes before every command.
  const std::string db =
      (std::filesystem::temp_directory_path() / ("mhm-latency-" + std::to_string(::getpid()) + ".db")).string();
  struct Cleanup {
    std::string db;
    ~Cleanup() {
      for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db + ext);
    }
  } cleanup{db};
  if (!std::getenv("MHM_LATENCY_NO_DB")) options.manager_args = {"--db", db};
  // Real-time when allowed (root), unless told not to (MHM_LATENCY_NO_RT).
  const bool realtime = !std::getenv("MHM_LATENCY_NO_RT") && ::geteuid() == 0;
  if (realtime) {  // the manager above the agents, the agents above the rest of the host
    options.manager_args.insert(options.manager_args.end(), {"--rt-priority", "50"});
    options.agent_args = {"--rt-priority", "40"};
  }
  Plant plant("OverDds.Latency", options);
  ASSERT_EQ(plant.start(), "");
  // The kiosk (this thread writes the requests) and the probe's threads, made
  // next, at the agents' level: on their own hosts they would wait for nobody.
  if (realtime) {
    ASSERT_EQ(wire::enter_realtime(40), std::nullopt);
  }
  Timeline timeline(plant.domain());
  std::this_thread::sleep_for(500ms);  // the probe's readers matched

  std::mt19937 rng(7);
  const int requests = 40;
  for (int i = 0; i < requests; ++i) {
    const int disc = static_cast<int>(rng() % static_cast<unsigned>(plant.config().discs));
    const std::string user = "probe" + std::to_string(i);
    const auto played = plant.play(user, i % plant.config().posts, disc);
    ASSERT_TRUE(std::holds_alternative<std::uint64_t>(played)) << std::get<core::Rejection>(played).reason;
    const auto id = std::get<std::uint64_t>(played);
    ASSERT_TRUE(plant.wait_for(id, core::RequestState::Playing, 30s));
    ASSERT_TRUE(std::holds_alternative<std::uint64_t>(plant.stop(user)));
    ASSERT_TRUE(plant.wait_for(id, core::RequestState::Done, 30s));
    timeline.wait_quiet(300ms, 10s);  // the disc's return ends before the next request
  }
  const auto samples = timeline.samples();
  const auto request_to_command = next_command_after(samples, Heard::Request, 500ms);
  const auto report_to_command = next_command_after(samples, Heard::Report, 50ms);
  const auto hop_out = command_hops(samples);
  const auto rss = rss_by_kind();
  const auto own = plant.fresh_snapshot();
  ASSERT_TRUE(own.has_value());

  std::cout << "[ over dds ] " << (realtime ? "manager SCHED_FIFO 50, agents and probe 40" : "normal priority")
            << (std::getenv("MHM_LATENCY_NO_DB") ? ", no store" : ", with its store") << "\n";
  std::cout << "[ over dds ] plant discovered and serving " << plant.discovery_s() << " s after launch\n";
  std::cout << "[ over dds ] written -> written: request -> first command: n " << request_to_command.size() << ", p50 "
            << percentile(request_to_command, 0.5) << " ms, p99 " << percentile(request_to_command, 0.99) << " ms\n";
  std::cout << "[ over dds ] written -> written: report -> next command:   n " << report_to_command.size() << ", p50 "
            << percentile(report_to_command, 0.5) << " ms, p99 " << percentile(report_to_command, 0.99) << " ms\n";
  std::cout << "[ over dds ] hop out, command written -> heard by the probe: n " << hop_out.size() << ", p50 "
            << percentile(hop_out, 0.5) << " ms, p99 " << percentile(hop_out, 0.99) << " ms\n";
  std::cout << "[ over dds ] the manager's own, arrival -> command written: request p50 "
            << own->request_to_command().p50_us() << " us, p99 " << own->request_to_command().p99_us() << " us (n "
            << own->request_to_command().samples() << "); report p50 " << own->report_to_command().p50_us()
            << " us, p99 " << own->report_to_command().p99_us() << " us (n " << own->report_to_command().samples()
            << ")\n";
  for (const auto& [name, mb] : rss) {
    std::cout << "[ over dds ] RSS " << name << ": " << mb.size() << " process(es), "
              << *std::max_element(mb.begin(), mb.end()) << " MB max\n";
  }
  EXPECT_GE(request_to_command.size(), static_cast<std::size_t>(requests * 3 / 4));
  EXPECT_GE(report_to_command.size(), static_cast<std::size_t>(requests));
  // Sanity bounds only: on a shared 2-core machine the tail follows the
  // load of everything else. The measured figures are what docs/RESULTS.md
  // reports against the 2 ms goal.
  EXPECT_LT(percentile(request_to_command, 0.99), 1000.0);
  EXPECT_LT(percentile(report_to_command, 0.99), 1000.0);
  // The manager counted what the probe saw: every request led to a command.
  EXPECT_GE(own->request_to_command().samples(), static_cast<std::uint64_t>(requests));
  EXPECT_GE(own->report_to_command().samples(), report_to_command.size() / 2);
  EXPECT_GE(own->request_to_command().p99_us(), own->request_to_command().p50_us());
}

}  // namespace
}  // namespace mhm::testing
