#include <algorithm>
#include <csignal>
#include <iostream>

#include "mhm/agents/agent.hpp"
#include "mhm/sim/devices.hpp"
#include "mhm/wire/cli.hpp"
#include "mhm/wire/partitions.hpp"

namespace mhm::agents {

namespace {

AgentSignals* g_signals = nullptr;  // for the handlers: lock-free atomics only

extern "C" void on_signal(int sig) {
  if (!g_signals) return;
  if (sig == SIGUSR1)
    g_signals->arm.store(static_cast<int>(Fault::FailNext));
  else if (sig == SIGUSR2)
    g_signals->arm.store(static_cast<int>(Fault::HangNext));
  else
    g_signals->stop.store(true);
}

void install_handlers(AgentSignals& signals) {
  g_signals = &signals;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(sig, &sa, nullptr);
}

Fault parse_fault(const std::string& text) {
  if (text == "fail-next") return Fault::FailNext;
  if (text == "hang-next") return Fault::HangNext;
  if (text == "jam") return Fault::Jam;
  return Fault::None;
}

bool needs_id(core::AgentKind kind) {
  return kind == core::AgentKind::LinearElement || kind == core::AgentKind::Player;
}

}  // namespace

int agent_main(int argc, char** argv, core::AgentKind kind) {
  core::AgentId id{kind, 0};
  CLI::App app("mhm agent " + core::to_string(id) +
               ": executes the commands addressed to it on a simulated device.\n"
               "SIGUSR1 arms fail-next, SIGUSR2 hang-next; SIGINT/SIGTERM stop it.");
  wire::CommonOptions common;
  wire::add_common_options(app, common);
  if (needs_id(kind)) app.add_option("--id", id.index, "column (linear element) or player number")->required();
  std::string inject = "none";
  app.add_option("--inject", inject, "fault armed at start")
      ->check(CLI::IsMember({"none", "fail-next", "hang-next", "jam"}))
      ->capture_default_str();
  int lease_ms = 1000;
  app.add_option("--lease-ms", lease_ms,
                 "liveliness lease of the status, refreshed every fifth of it (the manager's is 1000)")
      ->check(CLI::Range(50, 1000))
      ->capture_default_str();
  int cause_wait_ms = 0;
  app.add_option("--cause-wait-ms", cause_wait_ms,
                 "how long a command the device refuses waits for the reports of its causes before the refusal "
                 "is reported; 0: three quarters of the plant's planner.timeout_margin_s (at least 300 ms), so "
                 "the manager hears the refusal before it calls the action missing")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  bool verbose = false;
  app.add_flag("--verbose", verbose, "log every action's end, not only failures and faults");
  std::string state_file;
  app.add_option("--state-file", state_file,
                 "the simulated hardware's own record: written after every change, read at start");
  CLI11_PARSE(app, argc, argv);

  auto cfg = wire::load_config(common);
  if (auto* err = std::get_if<std::string>(&cfg)) {
    std::cerr << "config refused: " << *err << "\n";
    return 2;
  }
  const auto& plant = std::get<core::PlantConfig>(cfg);
  wire::AgentRef ref = wire::to_wire(id);
  if (auto checked = wire::from_wire(ref, plant); !wire::value(checked)) {
    std::cerr << "no such agent in " << common.config << ": " << wire::error(checked) << "\n";
    return 2;
  }
  wire::NodeOptions node_options = wire::node_options(common, core::to_string(id));
  // Secured, a handshake lost with one of these makes the agent join again;
  // one with a peer it never talks to (another column's player) does not matter.
  node_options.needed_peers = wire::peer_partitions(id, plant);
  node_options.needed_peers.emplace_back("mhm_manager");
  auto node = wire::Node::create(node_options);
  if (auto* err = std::get_if<wire::NodeError>(&node)) {
    std::cerr << err->message << "\n";
    return 3;
  }
  AgentOptions options;
  options.loop.time_scale = common.time_scale;
  options.loop.inject = parse_fault(inject);
  options.loop.verbose = verbose;
  const double wait_s =
      cause_wait_ms > 0 ? cause_wait_ms / 1000.0 : std::max(0.3, 0.75 * plant.planner.timeout_margin_s);
  options.loop.cause_wait = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  options.lease = std::chrono::milliseconds(lease_ms);
  options.state_file = state_file;
  AgentSignals signals;
  install_handlers(signals);
  Agent agent(id, plant, options, sim::make_device(id, plant), std::move(std::get<std::unique_ptr<wire::Node>>(node)));
  // Every change is in the state file already: the process ends without
  // deleting its participant (mhm/wire/node.hpp, exit_process).
  wire::exit_process(agent.run(signals));
}

}  // namespace mhm::agents
