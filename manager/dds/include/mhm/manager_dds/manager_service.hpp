#pragma once
// The manager process without the middleware: core::Manager on its own
// thread, fed by a queue of events that DDS listeners (or tests) post, and
// writing through a WireSink that the DDS node (or a test) implements.
//
// Two clocks: wall time (system clock, microseconds since the epoch, so that
// it goes on across a manager restart) paces snapshots and forgetting; core
// time is wall time times `time_scale`, so a manager driving a plant
// simulated 50x faster sees plant seconds.
//
// With a store (--db), every Manager call is one store transaction and what
// it sends is released after the commit (mhm/store/store_outputs.hpp); a
// manager restarted on a store that holds state first waits for the agents'
// statuses, then reconciles.

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <variant>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/manager_dds/agent_directory.hpp"
#include "mhm/manager_dds/event_queue.hpp"
#include "mhm/manager_dds/latency.hpp"
#include "mhm/manager_dds/reply_book.hpp"
#include "mhm/manager_dds/protocol.hpp"
#include "mhm/manager_dds/store_bridge.hpp"
#include "mhm/store/store_outputs.hpp"

namespace mhm::manager_dds {

using core::TimeUs;

// Facts the DDS listeners post for the AgentDirectory, GUIDs already plain.
// An agent's status: its truth (a restart, an audit) and what it matched.
struct StatusHeard {
  Participant participant;
  core::AgentId agent;
  MatchedBy matched;
  wire::AgentStatus status;
};
// A status writer removed (an orderly stop).
struct StatusLost {
  Participant participant;
};
// The manager's command writer of `partition` matched (or lost) a reader.
struct CommandReaderMatch {
  Participant participant;
  core::AgentId partition;
  bool matched{false};
};
// The manager's report reader matched (or lost) a writer.
struct ReportWriterMatch {
  Participant participant;
  bool matched{false};
};
struct Shutdown {};
// A user request and the role it came in (the partition of the reader that took it).
struct RoleRequest {
  wire::UserRequest request;
  Role role{Role::Kiosk};
};

using ManagerEvent = std::variant<RoleRequest, wire::Hint, wire::Report, StatusHeard, StatusLost, CommandReaderMatch,
                                  ReportWriterMatch, Shutdown>;

// Everything the manager writes. Calls come from the manager thread only.
class WireSink {
 public:
  virtual ~WireSink() = default;
  virtual void command(const wire::Command& c) = 0;
  virtual void request_status(const wire::RequestStatus& s) = 0;
  // A finished request leaves the transient-local history (bounded memory).
  virtual void forget_request(const wire::RequestStatus& s) = 0;
  virtual void reply(const wire::UserReply& r) = 0;
  virtual void snapshot(const wire::PlantSnapshot& s) = 0;
};

struct ServiceOptions {
  double time_scale{1.0};
  TimeUs snapshot_min_interval_us{200'000};  // on change, at most 5 Hz
  TimeUs snapshot_period_us{1'000'000};      // and at 1 Hz regardless
  TimeUs forget_after_us{30'000'000};        // a final status stays this long
  std::size_t max_remembered{2048};          // and at most this many (QosLimits::requests)
  // Live, an agent is in service only once it is ready for commands, both
  // sides of its matches with the manager seen (AgentDirectory): a command
  // sent before would be lost.
  bool agents_start_unknown{true};
  TimeUs restart_wait_us{3'000'000};      // a restart waits this long at most for every agent's status
  Participant self{};                     // the manager's own participant (AgentDirectory)
  std::chrono::milliseconds lease{1000};  // an agent status's lease (QosLimits::liveliness_lease)
};

class ManagerService : private core::ManagerOutputs {
 public:
  ManagerService(const core::PlantConfig& cfg, WireSink& sink, ServiceOptions options = {}, StoreStart store = {});
  ~ManagerService() override;

  using Clock = std::chrono::steady_clock;
  // Thread-safe: the only entry point for DDS threads. Stamped on arrival
  // for the dispatch latency.
  void post(ManagerEvent event) { queue_.push({Clock::now(), std::move(event)}); }
  // The manager thread: pops events and wakes for the core's timers and the
  // snapshot period, until a Shutdown event.
  void run();

  // The same steps run() takes, for tests that drive time by hand.
  // Returns false for Shutdown.
  bool handle(const ManagerEvent& event, TimeUs wall_now);
  // As handle(); a request or a report that arrived at `arrived` counts in
  // the dispatch latency when it leads to a command.
  bool handle(const ManagerEvent& event, TimeUs wall_now, Clock::time_point arrived);
  const LatencyWindow& request_latency() const { return request_latency_; }
  const LatencyWindow& report_latency() const { return report_latency_; }
  // Timers, and the agents' silence judged at `steady_now` (AgentDirectory::judge).
  void on_time(TimeUs wall_now, Clock::time_point steady_now = Clock::now());
  TimeUs next_deadline(TimeUs wall_now) const;
  const AgentDirectory& agents() const { return agents_; }

  const core::Manager& manager() const { return *manager_; }
  // A restart waits for the agents' statuses before the Manager exists.
  bool restarting() const { return manager_ == nullptr; }
  // Builds the Manager from the stored state and the statuses heard so far.
  void restart(TimeUs wall_now);
  const AgentTruth& agents_truth() const { return truth_; }
  const ReplyBook& replies() const { return replies_; }
  std::size_t remembered_final() const { return finished_.size(); }

 private:
  void send(const core::Action& command) override;
  void publish(const core::RequestStatus& status) override;
  void note(TimeUs now, const std::string& text) override;

  void on_report(const wire::Report& report);
  // A fact for the directory; its readiness changes reach the core.
  void on_fact(const ManagerEvent& event, Clock::time_point steady_now);
  void on_readiness(const std::vector<Readiness>& changes, TimeUs wall_now);
  void mark_agents_unknown(TimeUs now);
  void handle_request_event(const RoleRequest& request, TimeUs now);
  // A request or a hint answered once: a repeat gets the answer given
  // before (ReplyBook); `produce` runs only for a new one, in one Manager
  // call, its answer kept with its effect.
  void answer_once(const std::string& client, std::uint64_t seq, TimeUs now,
                   const std::function<wire::UserReply()>& produce);
  void remember(const wire::UserReply& reply);
  wire::UserReply audit(const wire::UserRequest& request, TimeUs now);
  void wait_for_agents();
  void start_fresh(TimeUs wall_now);
  // One Manager call; with a store, one transaction.
  template <class Call>
  void call(TimeUs now, Call&& c) {
    if (!store_outputs_) return c();
    if (auto e = store_outputs_->transact(*manager_, now, c)) store_failed(*e);
  }
  void store_failed(const store::StoreError& e);
  void publish_snapshot(TimeUs wall_now);
  void forget_old(TimeUs wall_now);
  TimeUs core_time(TimeUs wall_now) const;
  std::string since_started(TimeUs core_now) const;  // "+00:12:31.4"
  TimeUs wall_time(TimeUs core_now) const;
  TimeUs wall_clock() const;

  struct Finished {
    TimeUs at_wall;
    wire::RequestStatus status;
  };

  ServiceOptions options_;
  WireSink& sink_;
  struct Arrival {
    Clock::time_point at;
    ManagerEvent event;
  };
  // The sample being handled, until the first command it caused is written.
  struct Cause {
    LatencyWindow* window;
    Clock::time_point at;
  };
  EventQueue<Arrival> queue_;
  std::optional<Cause> cause_;
  LatencyWindow request_latency_;
  LatencyWindow report_latency_;
  TimeUs now_wall_{0};
  // The core's notes are stamped with plant time since this manager began
  // (+00:12:31.4): an absolute core time is wall time times the scale,
  // which reads as nothing.
  TimeUs started_core_{0};
  core::PlantConfig config_;
  StoreStart store_;
  std::unique_ptr<store::StoreOutputs> store_outputs_;
  AgentTruth truth_;
  AgentDirectory agents_;
  bool host_stalled_{false};        // many agents silent together, as last told
  Clock::time_point stall_told_{};  // when that was last told
  bool quiet_{false};               // the core's notes of agents never seen are not news
  // Agents that were in service once: an agent's first entry is the plant
  // starting, logged as one line once every agent is in (each at debug).
  std::set<core::AgentId> entered_;
  std::deque<ManagerEvent> deferred_;          // arrived while restarting
  std::vector<Readiness> deferred_readiness_;  // changed while restarting
  std::unique_ptr<core::Manager> manager_;
  ReplyBook replies_;
  std::deque<Finished> finished_;
  std::optional<core::ManagerSnapshot> last_snapshot_;
  TimeUs last_snapshot_wall_{-1};
  bool changed_{true};
};

}  // namespace mhm::manager_dds
