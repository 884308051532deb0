#pragma once
// The Motion and Housekeeping Manager: the one entry point of the core.
// Live, the DDS adapter calls it from the manager's own thread; in mhm_sim the
// event engine calls it in virtual time; in unit tests a test calls it by hand.
// It never reads a clock: every call gets `now`.

#include <memory>
#include <optional>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/hint_book.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"
#include "mhm/core/users.hpp"

namespace mhm::core {

// The seam to the outside world, implemented by the DDS adapter, the
// simulator and tests. Calls happen synchronously inside Manager calls.
class ManagerOutputs {
 public:
  virtual ~ManagerOutputs() = default;
  virtual void send(const Action& command) = 0;           // to the action's agent
  virtual void publish(const RequestStatus& status) = 0;  // every status change
  // Informational events (fault noticed, agent out of service...), for logs.
  // Implementations must not call back into the Manager from these calls:
  // schedule the consequence (a report, a refusal) as a later event.
  virtual void note(TimeUs /*now*/, const std::string& /*text*/) {}
  // For the store: a disc's place in the current state changed (a report,
  // a reconciliation, an audit repair); a user's record changed.
  virtual void disc_moved(DiscId /*disc*/, const Place& /*now_at*/) {}
  virtual void user_changed(const UserRecord& /*record*/) {}
};

// What survives a manager restart (the store keeps it, DESIGN.md section 3).
struct PersistedState {
  PlantState plant;                     // disc locations as last stored
  std::vector<RequestStatus> requests;  // accepted and not final
  std::vector<UserRecord> users;
  std::vector<double> statistics;  // RequestStatistics::raw()
  TimeUs statistics_reference{0};
  RequestId next_request{1};
  std::uint64_t next_action{1};   // the procedural net's next action id
  std::vector<DiscId> uncertain;  // discs whose whereabouts are not known
};

// One disc whose record the audit changes (or, without repair, would change).
struct AuditDifference {
  // Moved:   the agents have it elsewhere than the manager believed.
  // Missing: no agent has it; it is (or stays) uncertain.
  // Found:   it was uncertain and an agent has it, perhaps just where the
  //          manager believed: the audit clears the doubt, and the operator
  //          sees which uncertain discs it resolved.
  // Mode:    where the manager believed, in a player with no work, but the
  //          player is in another mode (it stopped playing by itself).
  enum class Kind : std::uint8_t { Moved, Missing, Found, Mode };
  DiscId disc{kNoDisc};
  Place manager;  // where the manager believed it was
  Place agents;   // where the agents say it is (None: no agent has it)
  Kind kind{Kind::Moved};
  PlayerMode manager_mode{PlayerMode::Empty};  // Mode only
  PlayerMode agents_mode{PlayerMode::Empty};
};

struct AuditReport {
  std::vector<AuditDifference> differences;  // every kind: its size is the total
  std::vector<DiscId> skipped;               // in the hands of an action in flight: not compared
  bool repaired{false};
  std::string text() const;  // one line per difference, for operators
};

struct ManagerSnapshot {
  int queued{0};  // accepted, not yet playing
  int playing{0};
  std::uint64_t served{0};  // reached playing at least once
  std::uint64_t ended{0};
  double wait_mean_s{0.0};
  std::size_t net_actions{0};     // actions in the procedural net
  std::size_t pending_macros{0};  // macro actions waiting in the planner's lists
  std::size_t in_flight{0};
};

class Manager {
 public:
  Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now);
  // Starts from a known plant state (a restart, or a test's layout).
  Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now, PlantState initial);
  // A restart: the stored state, reconciled with what the agents report
  // (`agents_truth`, their transient-local status) before serving. A request
  // whose disc is found playing at its post is playing; one whose disc is
  // found in a player (on the tray, loaded, playing to no post) goes on from
  // there; other requests on their way are planned again from where their
  // disc now is.
  Manager(const PlantConfig& cfg, ManagerOutputs& out, TimeUs now, const PersistedState& stored,
          const PlantState& agents_truth);
  ~Manager();
  Manager(const Manager&) = delete;
  Manager& operator=(const Manager&) = delete;

  // --- requests (DESIGN.md section 4)
  Result<RequestId> play(const PlayRequest& r, TimeUs now);
  Result<RequestId> stop(const UserId& user, TimeUs now);  // the request stopped
  Result<RequestId> cancel(RequestId id, TimeUs now);
  Result<RequestId> abandon(RequestId id, TimeUs now);  // the user gave up waiting
  Result<double> set_priority(const UserId& user, double factor, TimeUs now);
  // A browsing hint (DESIGN.md section 9): refused with the reason like a
  // request, or accepted; the text says what the manager does with it (the
  // disc fetched ahead, or why not).
  Result<std::string> hint(const Hint& h, TimeUs now);
  const HintCounts& hint_counts() const;

  // --- agents
  void on_report(const ActionReport& report, TimeUs now);
  // `back` (with alive): what the agent's latest status says of its action
  // in flight, which waited for its word while it was silent.
  void on_agent_alive(AgentId agent, bool alive, TimeUs now, const AgentReturn& back = {});
  // Each status of an agent whose action in flight waits for its word.
  void on_agent_status(AgentId agent, const AgentReturn& status, TimeUs now);
  bool awaits_word(AgentId agent) const;
  void set_in_service(AgentId agent, bool in_service, TimeUs now);

  // Compares the current state with the agents' truth (like a tape
  // library's audit). With repair, the manager adopts the agents' truth,
  // and discs found again are no longer uncertain; the report lists every
  // disc whose record that changes, a cleared doubt included.
  AuditReport audit(const PlantState& agents_truth, bool repair, TimeUs now);
  // Everything the store keeps, at `now`.
  PersistedState persisted(TimeUs now) const;

  // Timeouts, housekeeping, deferred planning. Call at next_wakeup() or later.
  void tick(TimeUs now);
  TimeUs next_wakeup() const;  // kNever when nothing is due

  // --- views
  const PlantConfig& config() const;
  const PlantState& current_state() const;
  PlantState virtual_state() const;
  const PlantState& predicted_state() const;
  const RequestStatus* request(RequestId id) const;
  std::vector<RequestStatus> requests() const;  // not yet final, by id
  ManagerSnapshot snapshot() const;
  // Popularity of each disc (decayed request count) at `now`.
  std::vector<double> popularity(TimeUs now) const;
  bool agent_in_service(AgentId a) const;
  // Why `a` is out of service, in words (the last reason given).
  std::string agent_out_of_service_why(AgentId a) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mhm::core
