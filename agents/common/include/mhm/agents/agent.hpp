#pragma once
// The one agent skeleton (DESIGN.md section 2): a DDS node with commands in,
// end-of-action reports and status out, liveliness; a Device (device.hpp)
// behind an AgentLoop (agent_loop.hpp), which holds all of the agent's logic.
// This shell is thin: it connects the loop to DDS and to the clock.
//
// Threads: Fast DDS listener callbacks only validate and enqueue; the agent's
// own thread (run()) feeds the loop those events and the time, writes what the
// loop gives out, and sleeps until the loop next needs waking. So device work
// never blocks a DDS thread.
//
// Seams: rejoin() makes a new participant (after a stall; a link watch may
// call it too); publish_status() is the one place a status is written (the
// loop only says it may have changed; the shell adds the matched endpoints,
// skips an unchanged one and refreshes it every fifth of the lease).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <fastdds/dds/common/InstanceHandle.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <variant>

#include "mhm/agents/agent_loop.hpp"
#include "mhm/agents/manager_link_watch.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"

namespace mhm::agents {

using Clock = std::chrono::steady_clock;

struct AgentOptions {
  LoopOptions loop;  // time scale, cause wait, fault armed at start
  // Liveliness lease of the status: refreshed every fifth of it.
  std::chrono::milliseconds lease{1000};
  std::string state_file;  // the hardware's own record (state_file.hpp); empty: none
};

// Process-wide requests from signal handlers, polled by run().
struct AgentSignals {
  std::atomic<bool> stop{false};
  std::atomic<int> arm{0};  // a Fault to arm, 0 none
};

class Agent {
 public:
  // Takes the node: it is destroyed first, so no listener outlives the agent.
  Agent(core::AgentId id, const core::PlantConfig& cfg, AgentOptions options, std::unique_ptr<Device> device,
        std::unique_ptr<wire::Node> node);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Runs until signals.stop; returns the process exit code.
  int run(AgentSignals& signals);

  // --- for the listener (DDS threads): validate and enqueue only
  void on_commands(std::vector<wire::Command> commands);
  void on_reports(std::vector<wire::Report> reports);
  void on_statuses(std::vector<wire::AgentStatus> statuses);
  void on_snapshots(const std::vector<wire::PlantSnapshot>& snapshots);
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
    std::string reason;
  };
  struct PeerStatus {
    wire::AgentStatus status;
  };
  // The manager's plant snapshot: does it list us as lost (ManagerLinkWatch)?
  struct ManagerSaid {
    bool lists_us_lost;
  };
  // One of our endpoints matched (+1) or lost (-1) one of a participant's.
  struct Match {
    wire::Participant participant;
    Link link;
    int change;
  };
  using Event = std::variant<Malformed, OwnCommand, PeerCommand, PeerReport, PeerStatus, ManagerSaid, Match>;

  class Listener;

  void enqueue(Event e);
  std::deque<Event> wait_events(Clock::time_point until);
  void handle(const Event& e, Clock::time_point now);
  void handle(const Match& m);
  void open_endpoints();
  void rejoin(const AgentSignals& signals, const std::string& why);
  void arm_from(AgentSignals& signals);
  void flush();  // writes what the loop gave out
  void publish_status(bool force = false);
  void publish(const wire::AgentStatus& s, bool force);
  wire::AgentStatus current_status() const;
  void save_record(const wire::AgentStatus& s);  // to --state-file, when its record changed
  Clock::duration status_refresh() const;
  void log(const std::string& line) const;

  core::AgentId id_;
  AgentOptions options_;
  AgentLoop loop_;

  // Written by DDS threads, read by run().
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Event> events_;

  // The agent thread's own state.
  wire::MatchedBy matched_;  // what our endpoints matched, said in our status
  std::optional<wire::AgentStatus> last_status_;
  Clock::time_point status_written_{};           // refreshed every status_refresh()
  std::optional<wire::AgentStatus> last_saved_;  // what the --state-file holds

  ManagerLinkWatch manager_link_{std::chrono::seconds(3)};  // a manager that no longer writes, or hears, us

  std::unique_ptr<Listener> listener_;
  wire::Writer<wire::Report> report_writer_;
  wire::Writer<wire::AgentStatus> status_writer_;
  wire::Reader<wire::Command> command_reader_;
  wire::Reader<wire::Report> report_reader_;
  wire::Reader<wire::AgentStatus> status_reader_;
  wire::Reader<wire::PlantSnapshot> snapshot_reader_;
  std::unique_ptr<wire::Node> node_;  // last: destroyed first
};

// The whole of an agent's main: flags, config, node, run, on the simulated
// device of `kind` (sim/devices). `kind` decides whether --id is needed
// (linear element, player).
int agent_main(int argc, char** argv, core::AgentKind kind);

}  // namespace mhm::agents
