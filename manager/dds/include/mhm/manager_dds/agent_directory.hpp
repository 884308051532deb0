#pragma once
// Which agents are in service, as the manager's own thread sees it: plain
// protocol logic over facts the DDS listeners post (a status heard, a match
// changed, a status writer gone), in the order the service loop handles
// them. No Fast DDS type, no lock, no thread: listeners convert GUIDs to
// Participant and post; expiry is a deadline of the service loop.
//
// Ready for commands. A reliable volatile sample written before both sides
// of its match exist is lost, so an agent is ready only when, on the
// manager's side, its status is alive, its participant's command reader has
// matched the manager's command writers of every partition it reads commands
// in (its own and its interlock peers', mhm/wire/partitions.hpp: a gripper
// must hear a rotation before it is given work at the carousel) and its
// report writer the manager's report reader; and, on its own side (its
// status says, mhm.idl EndpointMatch), it has matched as many of the
// manager's command writers and the report reader. An agent (re)starting is
// ready only once, besides, its reports and those of each live peer it hands
// discs to or from (peer_partitions) are matched by both ends, as their
// statuses say. Once ready it stays so while the rest holds.
//
// Alive. An agent writes a status at least every lease / 5. Silence is
// counted against what this thread has handled: a status is heard when the
// service loop handles it (one still queued is not silence, and the loop
// handles every queued fact before it judges), and time the loop itself was
// late past the deadline it asked for does not count (the manager stalled,
// not the agents). Silent for half a lease, an agent is suspect; suspect
// past the lease, it is gone, unless many agents fell silent together: that
// is the host or the network starving, not deaths one by one, and their
// verdict waits up to `kHostStallLeases` leases. A board of its own whose
// every agent fell silent while others are heard is cut off, not starving:
// its agents are gone at the lease. An orderly stop (its status
// writer removed) is gone at once. Death is told here, not by the DDS
// participant lease (docs/ARCHITECTURE.md, "When an agent is dead").

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/wire/matched.hpp"

namespace mhm::manager_dds {

// A DDS participant's GUID prefix as plain bytes: endpoints are tied to
// their agent by it.
using Participant = std::array<std::uint8_t, 12>;
// What an agent's endpoints matched, by the participant they matched.
using MatchedBy = std::map<Participant, wire::Matched>;

// An agent entering or leaving service.
struct Readiness {
  core::AgentId agent;
  bool ready{false};
};

class AgentDirectory {
 public:
  using Clock = std::chrono::steady_clock;
  // Many silent together wait this many leases for their verdict.
  static constexpr int kHostStallLeases = 5;

  // `self`: the manager's own participant, whose endpoints the agents must
  // have matched; `lease`: how long a status keeps its agent alive.
  AgentDirectory(const core::PlantConfig& cfg, const Participant& self, std::chrono::milliseconds lease);

  // Facts, each returning the agents whose readiness changed. `at`: when
  // the service loop handled the status.
  std::vector<Readiness> saw_status(const Participant& p, core::AgentId agent, MatchedBy matched, Clock::time_point at);
  // Only what it matched of the manager, for tests.
  std::vector<Readiness> saw_status(const Participant& p, core::AgentId agent, wire::Matched heard,
                                    Clock::time_point at);
  // Its status writer is gone (an orderly stop): gone at once.
  std::vector<Readiness> status_lost(const Participant& p);
  // A command reader matched (or lost) the manager's writer of `partition`'s commands.
  std::vector<Readiness> command_reader(const Participant& p, core::AgentId partition, bool matched);
  std::vector<Readiness> report_writer(const Participant& p, bool matched);

  // When judge() must run next (Clock::time_point::max(): nothing to judge).
  Clock::time_point next_deadline() const;
  // Judges silence at `now`, once every queued fact has been handled. Time
  // past next_deadline() was the loop's own lag, not the agents' silence.
  std::vector<Readiness> judge(Clock::time_point now);

  // Agents alive but out of service for `after` or longer, each with what it
  // still lacks; each is told again only `after` later.
  std::vector<std::string> overdue(Clock::time_point now, Clock::duration after);

  // Never heard at all since the manager started (not "gone").
  bool never_seen(core::AgentId agent) const { return heard_.count(agent) == 0; }
  bool suspect(core::AgentId agent) const;
  bool ready(core::AgentId agent) const { return ready_as_.count(agent) > 0; }
  // Many agents silent together: their verdicts wait (the host or the network).
  bool host_suspected() const;
  // Every agent of `agent`'s host silent while others are heard: that board
  // is cut off, and its agents' verdict does not wait.
  bool host_cut_off(core::AgentId agent) const;

 private:
  enum class Life { Alive, Suspect, Gone };
  struct Heard {
    Life life{Life::Alive};
    Clock::time_point at;  // its latest status, in the manager's attentive time
  };
  std::vector<Readiness> changes();
  // What keeps `writer`'s reports from `reader`: an end of theirs not matched.
  std::optional<std::string> link_gap(core::AgentId writer, core::AgentId reader) const;
  wire::Matched matched_of(core::AgentId agent, const Participant& remote) const;
  bool alive(core::AgentId agent) const;
  std::optional<std::string> unready_because(core::AgentId agent) const;
  // Fast DDS's vendor and host id: the first four bytes of a participant.
  using Host = std::array<std::uint8_t, 4>;
  static Host host_of(const Participant& p);
  struct Verdicts {
    std::set<Host> cut_off;  // hosts whose every agent fell silent while others are heard
    bool stalled{false};     // many silent together on hosts not cut off
  };
  Verdicts verdicts() const;
  // The verdict on a suspect comes this long after its latest status.
  Clock::duration verdict_after(core::AgentId agent, const Verdicts& v) const;

  Participant self_;
  Clock::duration lease_;
  std::map<core::AgentId, std::vector<std::string>> partitions_;    // each agent's command partitions
  std::map<core::AgentId, std::vector<core::AgentId>> mirrors_;     // the peers whose reports it reads
  std::map<core::AgentId, std::vector<core::AgentId>> readers_of_;  // the peers that read its reports
  std::map<Participant, core::AgentId> agent_of_;
  std::map<core::AgentId, Participant> participant_of_;
  std::map<core::AgentId, Heard> heard_;
  std::map<core::AgentId, MatchedBy> matched_;                     // the agent's side, from its latest status
  std::set<std::pair<Participant, std::string>> command_readers_;  // reader's participant, writer's partition
  std::set<Participant> report_writers_;
  // The agents in service, each with the participant it is ready as: its
  // peer links were checked for that one. A restart (a new participant) and
  // a return from out of service are checked again.
  std::map<core::AgentId, Participant> ready_as_;
  std::map<core::AgentId, Clock::time_point> unready_since_;  // alive, not in service, since (overdue)
};

}  // namespace mhm::manager_dds
