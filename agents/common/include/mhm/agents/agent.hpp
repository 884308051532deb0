#pragma once
// The one agent skeleton (DESIGN.md section 2): a DDS node with commands in,
// end-of-action reports and status out, liveliness; a simulated Device from
// sim/ in place of the hardware.
//
// Threads: Fast DDS listener callbacks only validate and enqueue; the agent's
// own thread (run()) executes device actions, waits their scaled duration,
// and publishes. So device work never blocks a DDS thread.
//
// Every agent keeps a PhysicalPlant: its own truth plus a mirror of its
// peers', kept by applying their successful reports (a report echoes its
// command). So hand-offs are known locally: the player learns a disc is on its
// tray, a gripper learns what is in a carousel slot, and the carousel learns a
// gripper is engaged from a peer's pick/place at the carousel until its report.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <variant>

#include <fastdds/dds/common/InstanceHandle.hpp>

#include "mhm/agents/manager_link_watch.hpp"
#include "mhm/sim/devices.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"

namespace mhm::agents {

using Clock = std::chrono::steady_clock;

struct AgentOptions {
  double time_scale{1.0};               // 50: actions take a fiftieth of their real time
  std::chrono::milliseconds lease{1000};  // liveliness lease of the status: refreshed every fifth of it
  sim::Fault inject{sim::Fault::None};  // armed at start
  std::string state_file;               // the hardware's own record (state_file.hpp); empty: none
};

// Process-wide requests from signal handlers, polled by run().
struct AgentSignals {
  std::atomic<bool> stop{false};
  std::atomic<int> arm{0};  // a sim::Fault to arm, 0 none
};

class Agent {
 public:
  // Takes the node: it is destroyed first, so no listener outlives the agent.
  Agent(core::AgentId id, const core::PlantConfig& cfg, AgentOptions options, std::unique_ptr<wire::Node> node);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Runs until signals.stop; returns the process exit code.
  int run(AgentSignals& signals);

  // --- for the listener (DDS threads): validate and enqueue only
  void on_commands(std::vector<wire::Command> commands);
  void on_reports(std::vector<wire::Report> reports);
  void on_statuses(std::vector<wire::AgentStatus> statuses);
  // Which of our endpoints matched (or lost) one of a remote participant's.
  enum class Link {
    CommandWriter,  // our command reader, its command writer
    ReportReader,   // our report writer, its report reader
    ReportWriter,   // our (peer) report reader, its report writer
  };
  void on_match(const eprosima::fastdds::dds::InstanceHandle_t& remote, Link link, int change);

 private:
  struct Malformed {
    wire::Command command;
    std::string reason;
  };
  struct OwnCommand {
    core::Action action;
  };
  struct PeerCommand {
    core::Action action;
  };
  struct PeerReport {
    core::Action action;
    bool ok;
  };
  struct PeerStatus {
    wire::AgentStatus status;
  };
  // One of our endpoints matched (+1) or lost (-1) one of a participant's.
  struct Match {
    wire::Participant participant;
    Link link;
    int change;
  };
  using Event = std::variant<Malformed, OwnCommand, PeerCommand, PeerReport, PeerStatus, Match>;

  struct Pending {
    core::Action action;
    Clock::time_point received;
  };
  struct InFlight {
    core::Action action;
    Clock::time_point ends;
  };

  class Listener;

  void enqueue(Event e);
  std::deque<Event> wait_events(Clock::time_point until);
  void handle(const Event& e);
  void handle(const Malformed& m);
  void handle(const OwnCommand& c);
  void handle(const PeerCommand& c);
  void handle(const PeerReport& r);
  void handle(const PeerStatus& s);
  void handle(const Match& m);
  void open_endpoints();
  void rejoin(const AgentSignals& signals, const std::string& why);
  void start_next();
  void finish_current();
  void arm_from(AgentSignals& signals);
  void publish_report(const core::Action& a, bool ok, const std::string& reason);
  void publish_status(bool force = false);
  void interlock(const core::Action& peer_action, bool on);
  Clock::duration scaled(core::TimeUs duration) const;
  Clock::duration status_refresh() const;
  void log(const std::string& line) const;

  core::AgentId id_;
  AgentOptions options_;
  sim::PhysicalPlant plant_;
  std::unique_ptr<sim::Device> device_;

  // Written by DDS threads, read by run().
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Event> events_;

  // The agent thread's own state.
  std::deque<Pending> pending_;               // own commands waiting for the device
  std::optional<Clock::time_point> retry_at_; // a refused command waits for peers' reports
  std::optional<InFlight> current_;
  std::set<core::AgentId> synced_peers_;      // peers whose first status was adopted
  wire::AgentActivity activity_;
  std::optional<wire::AgentStatus> last_status_;
  Clock::time_point status_written_{};         // refreshed every status_refresh()
  std::optional<wire::AgentStatus> last_saved_;  // what the --state-file holds

  ManagerLinkWatch manager_link_{std::chrono::seconds(3)};  // a manager that reads us but no longer writes

  std::unique_ptr<Listener> listener_;
  wire::Writer<wire::Report> report_writer_;
  wire::Writer<wire::AgentStatus> status_writer_;
  wire::Reader<wire::Command> command_reader_;
  wire::Reader<wire::Report> report_reader_;
  wire::Reader<wire::AgentStatus> status_reader_;
  std::unique_ptr<wire::Node> node_;  // last: destroyed first
};

// The whole of an agent's main: flags, config, node, run. `kind` decides
// whether --id is needed (linear element, player).
int agent_main(int argc, char** argv, core::AgentKind kind);

}  // namespace mhm::agents
