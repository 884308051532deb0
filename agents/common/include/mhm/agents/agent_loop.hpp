#pragma once
// The agent's loop (DESIGN.md section 2) with no DDS and no clock: it is fed
// events and the time they are handled at, and says what to publish and when
// it next needs waking. The DDS shell (agent.hpp) posts its listeners' news
// to one thread, which feeds this loop; unit tests feed it directly.
//
// It keeps a PhysicalPlant: its own device's truth plus a mirror of its
// peers', kept by applying their successful reports (a report echoes its
// command). So hand-offs are known locally: the player learns a disc is on its
// tray, a gripper learns what is in a carousel slot, and the carousel learns a
// gripper is engaged from a peer's pick/place at the carousel until its report.
//
// Commands carry their causes (core::Action::causes): the peers' actions whose
// ends enable them. The manager sends a command as soon as it has those
// reports; they reach this agent on other paths and may come later. So a
// command the device refuses while a cause is unheard is held, and tried again
// whenever the mirror changes, until it begins or `cause_wait` has passed.
// A cause is satisfied by its report or by its effect in the mirror (the
// device accepts the command): an agent that restarted, or that does not hear
// that peer, never heard old reports, but it learnt their effects from its
// peers' statuses, so a cause in the past never holds a command. A cause heard
// as failed refuses the command at once; a refusal with every cause heard is
// the device's own and is reported at once.
//
// A link cut past the participant lease loses the reports written meanwhile,
// for good. What a picture misses then is learnt from statuses, which always
// arrive: a peer's part from its status when it is heard again after a
// silence (as at a start); a hand-off at one of our places from the
// hand-offs listed in the status of the linear element that made it; and our
// own hand-off at a peer's place that the peer's status does not know yet is
// kept over that status. At one place the action with the larger id is the
// newer: the manager plans the actions at a place one after another.
//
// A command is run once: a command whose action id this agent has received
// before (waiting, running or ended) is a replay, a recorded copy written
// again on the bus or a resend, and is logged and dropped. The ids are
// unique over the plant's life while the manager keeps its store (it goes
// on from the stored count), so a remembered id is never a new action's; a
// manager run without a store starts again at 1 (idl/WIRE.md).

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mhm/agents/device.hpp"
#include "mhm/agents/faulty_device.hpp"
#include "mhm/wire/agent_status.hpp"

namespace mhm::agents {

using Clock = std::chrono::steady_clock;

struct LoopOptions {
  double time_scale{1.0};  // 50: actions take a fiftieth of their real time
  // How long a command waits for the reports of its unheard causes before
  // its refusal is reported. Below the manager's timeout margin, so the
  // manager hears the refusal before it calls the action missing.
  Clock::duration cause_wait{std::chrono::milliseconds(1500)};
  // A peer not heard from for this long may have had its link cut past the
  // participant lease, and its reports of the gap are lost to us: its part
  // is learnt again from its next status, as at a start. Shorter gaps lose
  // nothing (reports are reliable within the participant lease,
  // wire::kParticipantLease, 10 s); half of it leaves room.
  Clock::duration resync_after{std::chrono::seconds(5)};
  Fault inject{Fault::None};  // armed at start
  // A line for every action's end; by default only what an operator acts
  // on (a failure, a refusal, a fault) is logged, so a plant's console
  // shows state changes, not its traffic.
  bool verbose{false};
};

// What to publish, gathered since the last take().
struct Outbox {
  std::vector<wire::Report> reports;
  bool status_changed{false};    // our status may differ from the last one published
  std::vector<std::string> log;  // one line each
};

// The latest `kept` ids put in, the oldest forgotten first.
class RecentIds {
 public:
  explicit RecentIds(std::size_t kept) : kept_(kept) {}
  // False when it was there already.
  bool insert(core::ActionId id);
  void erase(core::ActionId id) { ids_.erase(id); }
  bool contains(core::ActionId id) const { return ids_.contains(id); }

 private:
  std::size_t kept_;
  std::set<core::ActionId> ids_;
  std::deque<core::ActionId> order_;  // oldest first
};

class AgentLoop {
 public:
  // Any device: a board's driver or a simulated one. Fault injection
  // (FaultyDevice) is put around it here.
  AgentLoop(core::AgentId id, const core::PlantConfig& cfg, LoopOptions options, std::unique_ptr<Device> device);

  // --- events
  void command(const core::Action& a, Clock::time_point now);         // addressed to us
  void malformed(const wire::Command& c, const std::string& reason);  // addressed to us, unreadable
  void peer_command(const core::Action& a,
                    Clock::time_point now);  // a peer's: may hold an interlock
  void peer_report(const core::Action& a, bool ok, const std::string& reason, Clock::time_point now);
  void peer_status(const wire::AgentStatus& s, Clock::time_point now);
  void arm(Fault f);
  // The device's action due ends; a hold past its bound is refused.
  void tick(Clock::time_point now);
  // We joined again as a new participant: peers' reports of the gap are lost
  // to us, so their parts are learnt again from their statuses, as at a
  // start, and no interlock from before is held.
  void forget_peers();
  // A restart read back from its record its latest end of action, its
  // hand-offs and the latest action at each of its hand-off places; those
  // actions of its own are taken for received, so a replay of one is not
  // run again.
  void resume(const wire::AgentActivity& record);

  // --- what to do
  // When tick() is next due; none: only on an event.
  std::optional<Clock::time_point> next_wake() const;
  Outbox take();

  // --- what we are
  core::AgentId id() const { return id_; }
  // For the status: everything but the matched endpoints (the shell's).
  wire::AgentActivity activity() const;
  const PhysicalPlant& plant() const { return plant_; }
  PhysicalPlant& plant() { return plant_; }  // to resume from a record at start
  Fault fault() const { return device_->fault(); }
  std::size_t waiting() const { return pending_.size(); }  // commands not begun
  core::ActionId current_action() const { return current_ ? current_->action.id : 0; }

 private:
  struct Pending {
    core::Action action;
    Clock::time_point received;
  };
  struct InFlight {
    core::Action action;
    Clock::time_point ends;
  };

  void start_next(Clock::time_point now);
  void finish_current();
  void refuse(const core::Action& a, const std::string& reason);
  void report(const core::Action& a, bool ok, const std::string& reason);
  void interlock(const core::Action& peer_action, bool on);
  void heard(core::ActionId id, bool ok, const std::string& reason);
  void learn_missed_report(const core::AgentId& peer, const wire::AgentStatus& s, Clock::time_point now);
  void learn_missed_handoffs(const core::AgentId& peer, const wire::AgentStatus& s, Clock::time_point now);
  void replay_handoffs_to(const core::AgentId& peer, const wire::AgentStatus& s);
  void handed_off(const wire::Report& r);
  void mark_place(std::size_t index, core::ActionId id);
  bool undone_by_late_report(const core::Action& a) const;
  std::optional<core::Action> action_of(const wire::Report& r, const core::AgentId& by) const;
  std::optional<std::string> failed_cause(const core::Action& a) const;
  std::vector<core::ActionId> unheard_causes(const core::Action& a) const;
  Clock::duration scaled(core::TimeUs duration) const;
  bool replayed(core::ActionId id);
  void log(std::string line) { out_.log.push_back(std::move(line)); }

  core::AgentId id_;
  LoopOptions options_;
  PhysicalPlant plant_;
  std::unique_ptr<FaultyDevice> device_;

  std::deque<Pending> pending_;  // own commands waiting for the device
  std::optional<InFlight> current_;
  std::set<core::AgentId> synced_peers_;                   // peers whose first status was adopted
  std::map<core::AgentId, Clock::time_point> peer_heard_;  // each peer's latest status
  // By our hand-off place: the latest hand-off learnt there from a status
  // before its report, which older reports coming late must not undo.
  std::map<std::size_t, core::ActionId> learnt_at_;
  wire::AgentActivity activity_;
  // Peers' reports heard, by action id: the latest ones (kHeardKept),
  // oldest first in heard_order_.
  struct Heard {
    bool ok;
    std::string reason;
  };
  std::map<core::ActionId, Heard> heard_;
  std::deque<core::ActionId> heard_order_;
  // Peers' commands heard whose reports are not: only an end this process
  // saw begin can be learnt from a status later.
  RecentIds unreported_;
  // Our own commands received (waiting, running or ended; and, after a
  // restart, the actions of the record): one received again is a replay.
  RecentIds received_;
  Outbox out_;
};

}  // namespace mhm::agents
