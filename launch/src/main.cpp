// mhm_launch FILE [--domain N] [--time-scale X] [--load R [--load-duration S]]
//                  [--workload FILE] [--transport T] [--bin-dir DIR] [--dashboard PORT]
//                  [--peer ADDR... | --discovery-server ADDR:PORT [--start-discovery-server]]
//                  [--only NAME-PREFIX...] [--verbose]
// mhm_launch --compose FILE > docker-compose.yml: the plant for docker-compose.
// Starts the manager and every agent of the plant in FILE as separate
// processes, prefixes their lines with their names, keeps a one-line summary
// from mhm/plant_state, and stops them all on Ctrl-C or SIGTERM: the load
// generator first, so that it can still cut its users off at the manager
// and print its summary, then the manager, then the others.
// Exit: 0 after a requested stop, 1 when a process failed to start or ended
// early (or the manager ended), 2 on bad arguments, config or workload.

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "children.hpp"
#include "compose.hpp"
#include "mhm/core/human_units.hpp"
#include "mhm/sim/workload.hpp"
#include "mhm/wire/cli.hpp"
#include "mhm/wire/qos.hpp"
#include "mhm/wire/topics.hpp"
#include "pki.hpp"
#include "plan.hpp"

namespace mhm::launch {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// The load generator's time to stop: a call to the manager under way (its
// --timeout, 5 s) and then its finish (cancels, stops and their ends, 5 s
// at most), with some room for a slow machine. It usually takes a second.
constexpr std::chrono::milliseconds kLoadgenGrace{12000};

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const auto candidate = fs::path(dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return {};
}

std::string own_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

// Children's lines, prefixed; on a terminal the summary stays the last line.
class Console {
 public:
  Console() : live_(::isatty(STDOUT_FILENO) != 0) {}
  void line(const std::string& name, const std::string& text) {
    clear_summary();
    std::cout << std::left << std::setw(18) << name << "| " << text << '\n';
    redraw_summary();
  }
  void note(const std::string& text) { line("mhm_launch", text); }
  void summary(const std::string& text) {
    if (text == summary_) return;
    summary_ = text;
    fresh_ = true;
    if (live_) {
      clear_summary();
      redraw_summary();
    }
  }
  // A log file gets the summary at most every 5 s, and only when it changed.
  void tick(Clock::time_point now) {
    if (live_ || !fresh_ || now - last_printed_ < std::chrono::seconds(5)) return;
    fresh_ = false;
    last_printed_ = now;
    std::cout << std::left << std::setw(18) << "summary"
              << "| " << summary_ << std::endl;
  }
  void finish() {
    clear_summary();
    std::cout.flush();
  }

 private:
  void clear_summary() {
    if (live_ && shown_) std::cout << "\r\033[K";
    shown_ = false;
  }
  void redraw_summary() {
    if (live_ && !summary_.empty()) {
      std::cout << "\033[1m" << summary_ << "\033[0m" << std::flush;
      shown_ = true;
    } else {
      std::cout.flush();
    }
  }
  bool live_;
  bool shown_{false};
  bool fresh_{false};
  std::string summary_;
  Clock::time_point last_printed_{};
};

std::string summary_of(const wire::PlantSnapshot& s) {
  std::ostringstream o;
  o << "queued " << s.queued() << " | playing " << s.playing() << " | served " << s.served() << " | mean wait "
    << core::figure(s.wait_mean_s()) << " s";
  // An agent not yet in service since the start is the plant starting, not an alarm.
  std::size_t starting = 0;
  for (const auto& why : s.out_of_service_why()) starting += wire::starting(why.to_string()) ? 1 : 0;
  if (s.out_of_service().size() > starting) o << " | out of service " << s.out_of_service().size() - starting;
  if (starting > 0) o << " | starting " << starting;
  return o.str();
}

struct Launcher {
  LaunchOptions options;
  core::PlantConfig cfg;
  std::chrono::milliseconds startup{3000};
  Children children;
  Console console;

  int run(int signal_fd, wire::NodeOptions node_options);

 private:
  bool start_all();
  // False when an exit means the plant cannot go on.
  bool on_exit(const Child& c, bool starting);
  void show(const std::vector<Line>& lines) {
    for (const auto& l : lines) console.line(l.name, l.text);
  }
};

bool Launcher::start_all() {
  for (const auto& spec : plant_processes(cfg, options)) {
    if (spec.name == "manager" && !fs::exists(spec.binary)) {
      console.note(spec.binary + " is not built: starting the agents only");
      continue;
    }
    if (auto err = children.start(spec)) {
      console.note(spec.name + ": " + *err);
      return false;
    }
  }
  std::ostringstream o;
  o << "started " << children.all().size() << " processes on domain " << options.domain << " (" << options.transport
    << ", time scale " << options.time_scale;
  if (options.posts) o << ", " << *options.posts << " posts from the workload";
  o << ")";
  if (!options.discovery_server.empty())
    o << ", discovery by the server " << options.discovery_server;
  else if (!options.peers.empty())
    o << ", discovery by unicast peers (no multicast)";
  console.note(o.str());
  if (options.dashboard_port)
    console.note("the dashboard: http://127.0.0.1:" + std::to_string(*options.dashboard_port) + "/");
  return true;
}

bool Launcher::on_exit(const Child& c, bool starting) {
  const std::string how = describe_wait_status(*c.wait_status);
  const bool clean = WIFEXITED(*c.wait_status) && WEXITSTATUS(*c.wait_status) == 0;
  if (c.spec.name == kLoadgenName && clean && !starting) {
    console.note("the load generator finished");
    return true;
  }
  console.note(c.spec.name + " ended (" + how + ")" + (starting ? " while starting" : ""));
  // The plant runs on without its view (a port in use, say): the line above says why.
  if (c.spec.name == kDashboardName) return true;
  return !starting && c.spec.name != "manager";
}

int Launcher::run(int signal_fd, wire::NodeOptions node_options) {
  if (!start_all()) {
    show(children.stop_all(std::chrono::milliseconds(2000)));
    return 1;
  }
  // Its own participant (the summary's reader) takes the turn after the plant's.
  node_options.join_delay = std::chrono::milliseconds(static_cast<long>(children.all().size()) * options.join_gap_ms);
  // The summary reader comes after the children: fork from a process with
  // no Fast DDS threads yet.
  auto made = wire::Node::create(node_options);
  std::unique_ptr<wire::Node> node;
  wire::Reader<wire::PlantSnapshot> snapshots;
  if (auto* n = std::get_if<std::unique_ptr<wire::Node>>(&made)) {
    node = std::move(*n);
    snapshots = node->reader<wire::PlantSnapshot>(wire::topics::kPlantState, wire::qos::snapshot_reader());
  } else {
    console.note("no summary: " + std::get<wire::NodeError>(made).message);
  }

  const auto started = Clock::now();
  int code = 0;
  bool stop = false;
  while (!stop) {
    bool signalled = false;
    show(children.poll(std::chrono::milliseconds(200), signal_fd, &signalled));
    if (signalled) {
      signalfd_siginfo info{};
      [[maybe_unused]] auto n = ::read(signal_fd, &info, sizeof info);
      console.note(std::string("stopping on ") + ::strsignal(static_cast<int>(info.ssi_signo)));
      stop = true;
    }
    const bool starting = Clock::now() - started < startup;
    for (const Child* c : children.exited()) {
      if (!on_exit(*c, starting)) {
        code = 1;
        stop = true;
      }
    }
    if (node) {
      for (const auto& s : snapshots.take()) console.summary(summary_of(s));
    }
    console.tick(Clock::now());
    if (children.all_gone()) stop = true;
  }
  node.reset();
  show(children.stop(kLoadgenGrace, [](const Child& c) { return c.spec.name == kLoadgenName; }));
  // The manager next: agents stopping under it would each be news to it ("gone").
  show(children.stop(std::chrono::milliseconds(3000), [](const Child& c) { return c.spec.name == "manager"; }));
  show(children.stop_all(std::chrono::milliseconds(3000)));
  int clean = 0;
  for (const Child* c : children.exited()) {
    if (WIFEXITED(*c->wait_status) && WEXITSTATUS(*c->wait_status) == 0)
      ++clean;
    else
      console.note(c->spec.name + " stopped (" + describe_wait_status(*c->wait_status) + ")");
  }
  if (clean > 0) console.note(std::to_string(clean) + " processes stopped cleanly");
  console.note(code == 0 ? "all processes stopped" : "stopped everything after a failure");
  console.finish();
  return code;
}

}  // namespace
}  // namespace mhm::launch

int main(int argc, char** argv) {
  using namespace mhm;
  CLI::App app("mhm_launch: the whole simulated plant (manager, agents, optional load) as separate processes");
  wire::CommonOptions common;
  launch::LaunchOptions options;
  app.add_option("file", options.plant_file, "plant file (launch/plant.yaml)")->required()->check(CLI::ExistingFile);
  wire::add_common_options(
      app, common, static_cast<unsigned>(wire::CommonFlag::Dds) | static_cast<unsigned>(wire::CommonFlag::TimeScale));
  double load = 0.0;
  auto* load_opt = app.add_option("--load", load, "start mhm_loadgen with this many requests per minute")
                       ->check(CLI::PositiveNumber);
  double load_duration = 0.0;
  auto* duration_opt = app.add_option("--load-duration", load_duration,
                                      "wall seconds of load (mhm_loadgen --duration); default: as long as the launch")
                           ->check(CLI::PositiveNumber);
  std::string workload;
  auto* workload_opt = app.add_option("--workload", workload, "mhm_loadgen --workload FILE; its posts are the plant's")
                           ->check(CLI::ExistingFile);
  options.bin_dir = launch::own_dir();
  app.add_option("--bin-dir", options.bin_dir, "where the mhm binaries are")->capture_default_str();
  std::string state_dir;
  auto* state_opt = app.add_option("--state-dir", state_dir,
                                   "keep the manager's store (mhm.db) and the devices' state files here, "
                                   "so the next launch resumes the library as it was");
  int dashboard_port = 0;
  auto* dashboard_opt =
      app.add_option("--dashboard", dashboard_port, "start mhm_dashboard on this HTTP port (loopback)")
          ->check(CLI::Range(1, 65535));
  std::string pki_dir;
  auto* pki_opt = app.add_option("--pki-documents", pki_dir,
                                 "write the plant's unsigned DDS Security documents (governance, each identity's "
                                 "permissions) into DIR and exit: launch/make-pki.sh signs them");
  bool compose = false;
  app.add_flag("--compose", compose, "print the plant as a docker-compose file and exit (docker-compose.yml)");
  bool verbose = false;
  app.add_flag("--verbose", verbose,
               "every action's end and each agent's start (by default: state changes, failures and faults)");
  bool no_manager = false;
  app.add_flag("--no-manager", no_manager, "agents only (tests, or a manager run elsewhere)");
  double startup_s = 3.0;
  app.add_option("--startup-s", startup_s, "a process ending within this time failed to start")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  int join_gap_ms = -1;
  app.add_option("--join-gap-ms", join_gap_ms,
                 "each process joins the domain this long after the one before it (--join-delay-ms); default: 300 "
                 "with --security, so the plant authenticates in turns, else 0")
      ->check(CLI::Range(0, 10000));
  bool start_server = false;
  app.add_flag("--start-discovery-server", start_server,
               "start fast-discovery-server (id 0) on --discovery-server's ADDR:PORT, before the plant");
  app.add_option("--only", options.only,
                 "start only the processes whose names begin so (a board's share: linear_element, carousel, "
                 "player/3); repeatable");
  CLI11_PARSE(app, argc, argv);
  if (start_server) {
    if (common.discovery_server.empty()) {
      std::cerr << "--start-discovery-server needs --discovery-server ADDR:PORT\n";
      return 2;
    }
    options.discovery_server_binary = launch::find_on_path("fast-discovery-server");
    if (options.discovery_server_binary.empty()) {
      std::cerr << "--start-discovery-server: fast-discovery-server is not on PATH (Debian: fastdds-tools)\n";
      return 2;
    }
  }
  options.peers = common.peers;
  options.discovery_server = common.discovery_server;
  const std::string raw_security = common.security;
  if (!common.security.empty()) {
    // Absolute, as every child gets it; a child's missing identity is named
    // by the child (Node::create) as it starts.
    std::error_code bad;
    options.security = std::filesystem::absolute(common.security, bad).string();
    common.security = options.security;
  }

  auto loaded = core::load_plant_config(options.plant_file);
  if (auto* err = std::get_if<core::ConfigError>(&loaded)) {
    std::cerr << "config refused: " << err->message() << "\n";
    return 2;
  }
  if (pki_opt->count()) {
    const auto err = launch::write_pki_documents(std::get<core::PlantConfig>(loaded), pki_dir);
    if (!err.empty()) std::cerr << "mhm_launch: " << err << "\n";
    return err.empty() ? 0 : 2;
  }
  if (compose) {
    // The directory as given (relative to the compose file), not made absolute.
    std::cout << launch::compose_file(std::get<core::PlantConfig>(loaded), options.plant_file, raw_security);
    return 0;
  }
  if (workload_opt->count()) {
    // Read here too, for its posts: the whole plant gets them (--posts),
    // as mhm_sim's plant does; a bad file stops the launch before anything starts.
    auto w = sim::load_workload(workload);
    if (auto* err = std::get_if<sim::WorkloadError>(&w)) {
      std::cerr << "workload refused: " << err->message() << "\n";
      return 2;
    }
    auto with_posts = sim::plant_for(std::get<core::PlantConfig>(loaded), std::get<sim::Workload>(w));
    if (auto* err = std::get_if<std::string>(&with_posts)) {
      std::cerr << "config refused: " << *err << "\n";
      return 2;
    }
    loaded = std::get<core::PlantConfig>(std::move(with_posts));
    options.posts = std::get<sim::Workload>(w).posts;
  }
  options.domain = common.domain;
  options.transport = common.transport;
  options.time_scale = common.time_scale;
  if (load_opt->count()) options.load_rate_per_min = load;
  if (duration_opt->count()) options.load_duration_s = load_duration;
  if (workload_opt->count()) options.workload = workload;
  options.with_manager = !no_manager;
  options.join_gap_ms = join_gap_ms >= 0 ? join_gap_ms : options.security.empty() ? 0 : launch::kSecuredJoinGapMs;
  options.verbose = verbose;
  if (dashboard_opt->count()) options.dashboard_port = dashboard_port;
  if (state_opt->count()) {
    std::error_code made;
    std::filesystem::create_directories(state_dir, made);
    if (made) {
      std::cerr << "state directory " << state_dir << " cannot be made: " << made.message() << "\n";
      return 2;
    }
    options.state_dir = state_dir;
  }

  // Signals become readable on a descriptor, handled in the main loop.
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  ::sigprocmask(SIG_BLOCK, &set, nullptr);
  const int signal_fd = ::signalfd(-1, &set, SFD_CLOEXEC);

  launch::Launcher launcher;
  launcher.options = options;
  launcher.cfg = std::get<core::PlantConfig>(loaded);
  launcher.startup = std::chrono::milliseconds(static_cast<long>(startup_s * 1000));
  // Its summary reader's participant is not deleted (mhm/wire/node.hpp,
  // exit_process): its goodbye would reach every process still running.
  wire::keep_participants_to_exit();
  wire::exit_process(launcher.run(signal_fd, wire::node_options(common, "mhm_launch", "viewer")));
}
