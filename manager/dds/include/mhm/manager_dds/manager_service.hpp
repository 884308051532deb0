#pragma once
// The manager process without the middleware: core::Manager on its own
// thread, fed by a queue of events that DDS listeners (or tests) post, and
// writing through a WireSink that the DDS node (or a test) implements.
//
// Two clocks: wall time (steady clock, microseconds since start) paces
// snapshots and forgetting; core time is wall time times `time_scale`, so a
// manager driving a plant simulated 50x faster sees plant seconds.

#include <deque>
#include <memory>
#include <optional>
#include <variant>

#include "mhm/wire/types.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/manager_dds/event_queue.hpp"

namespace mhm::manager_dds {

using core::TimeUs;

// An agent's liveliness as the AgentStatus reader saw it.
struct AgentLiveliness {
  core::AgentId agent;
  bool alive{true};
};
struct Shutdown {};

using ManagerEvent = std::variant<wire::UserRequest, wire::Report, AgentLiveliness, Shutdown>;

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
  // Live, an agent is in service only once it has been seen (its status and
  // its command reader matched): a command sent before would be lost.
  bool agents_start_unknown{true};
};

class ManagerService : private core::ManagerOutputs {
 public:
  ManagerService(const core::PlantConfig& cfg, WireSink& sink, ServiceOptions options = {});
  ~ManagerService() override;

  // Thread-safe: the only entry point for DDS threads.
  void post(ManagerEvent event) { queue_.push(std::move(event)); }
  // The manager thread: pops events and wakes for the core's timers and the
  // snapshot period, until a Shutdown event.
  void run();

  // The same steps run() takes, for tests that drive time by hand.
  // Returns false for Shutdown.
  bool handle(const ManagerEvent& event, TimeUs wall_now);
  void on_time(TimeUs wall_now);
  TimeUs next_deadline(TimeUs wall_now) const;

  const core::Manager& manager() const { return *manager_; }
  std::size_t remembered_final() const { return finished_.size(); }

 private:
  void send(const core::Action& command) override;
  void publish(const core::RequestStatus& status) override;
  void note(TimeUs now, const std::string& text) override;

  void on_report(const wire::Report& report);
  void publish_snapshot(TimeUs wall_now);
  void forget_old(TimeUs wall_now);
  TimeUs core_time(TimeUs wall_now) const;
  TimeUs wall_time(TimeUs core_now) const;
  TimeUs wall_clock() const;

  struct Finished {
    TimeUs at_wall;
    wire::RequestStatus status;
  };

  ServiceOptions options_;
  WireSink& sink_;
  EventQueue<ManagerEvent> queue_;
  EventQueue<ManagerEvent>::Clock::time_point start_;
  TimeUs now_wall_{0};
  std::unique_ptr<core::Manager> manager_;
  std::deque<Finished> finished_;
  std::optional<core::ManagerSnapshot> last_snapshot_;
  TimeUs last_snapshot_wall_{-1};
  bool changed_{true};
};

}  // namespace mhm::manager_dds
