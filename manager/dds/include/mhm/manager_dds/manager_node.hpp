#pragma once
// The manager's DDS side. Writers implement WireSink (called from the
// manager thread); reader listeners run on Fast DDS threads and only post
// events to the ManagerService queue.

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <variant>

#include <fastdds/dds/common/InstanceHandle.hpp>

#include "mhm/core/config.hpp"
#include "mhm/manager_dds/manager_service.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"

namespace mhm::manager_dds {

namespace dds = eprosima::fastdds::dds;
using PostEvent = std::function<void(ManagerEvent)>;

// Which agents are ready for commands. A reliable volatile sample written
// before both sides of its match exist is lost, so an agent is ready only
// when, on the manager's side, its status is alive, its participant's command
// reader has matched the manager's command writers of every partition it
// reads commands in (its own and its interlock peers',
// mhm/wire/partitions.hpp: a gripper must hear a rotation before it is given
// work at the carousel) and its report writer the manager's report reader;
// and, on its own side (its status says, mhm.idl EndpointMatch), it has
// matched as many of the manager's command writers and the report reader.
// An agent (re)starting is ready only once, besides, its reports and those
// of each live peer it hands discs to or from (mhm/wire/partitions.hpp
// peer_partitions) are matched by both ends, as their statuses say: a peer
// that missed a restarted gripper's place report would refuse to load the
// disc. Once ready it stays so while the rest holds (a peer restarting waits
// for those links itself).
// Endpoints are tied to their agent by their participant (GUID prefix).
//
// An agent is alive while its statuses keep coming: it writes one at least
// every lease / 5 (agents/common agent.cpp), and one not renewed within the
// lease is gone. Death is told here, not by the DDS participant lease, which
// is long (idl/src/node.cpp): a participant lease that expires on one side
// only (a stalled process, a one-way link) leaves Fast DDS 2.9 without the
// matches it had, for good (tests/faults AgentStalled). A status stream that
// merely paused resumes on the same matches.
// Each update returns the agents whose readiness changed.
class AgentDirectory {
 public:
  using Participant = eprosima::fastrtps::rtps::GuidPrefix_t;
  using Clock = std::chrono::steady_clock;
  // `self`: the manager's own participant, whose endpoints the agents must
  // have matched; `lease`: how long a status keeps its agent alive.
  AgentDirectory(const core::PlantConfig& cfg, const Participant& self, std::chrono::milliseconds lease);
  std::vector<AgentLiveliness> saw_status(const dds::InstanceHandle_t& writer, core::AgentId agent,
                                          const wire::AgentStatus& status, Clock::time_point at);
  std::vector<AgentLiveliness> status_lost(const dds::InstanceHandle_t& writer);
  // Agents whose latest status is older than the lease at `now` are gone.
  std::vector<AgentLiveliness> expire(Clock::time_point now);
  // The watchdog itself was late (the manager stalled): statuses may wait
  // unread in DDS, so the live agents' latest count as of now.
  void excuse(Clock::time_point now);
  // Agents alive but out of service for `after` or longer, each with what it
  // still lacks; each is told again only `after` later.
  std::vector<std::string> overdue(Clock::time_point now, Clock::duration after);
  // A command reader matched (or lost) the writer of `partition`'s commands.
  std::vector<AgentLiveliness> command_reader(const dds::InstanceHandle_t& reader, core::AgentId partition,
                                              bool matched);
  // The same by participant, for tests. `matched`: what the agent's endpoints
  // matched, by participant; `heard`: of the manager's only.
  std::vector<AgentLiveliness> saw_status(const Participant& p, core::AgentId agent, wire::MatchedBy matched,
                                          Clock::time_point at);
  std::vector<AgentLiveliness> saw_status(const Participant& p, core::AgentId agent, wire::Matched heard,
                                          Clock::time_point at);
  std::vector<AgentLiveliness> command_reader(const Participant& p, core::AgentId partition, bool matched);
  std::vector<AgentLiveliness> report_writer(const Participant& p, bool matched);
  std::vector<AgentLiveliness> report_writer(const dds::InstanceHandle_t& writer, bool matched);

 private:
  std::vector<AgentLiveliness> changes();
  // What keeps `writer`'s reports from `reader`: an end of theirs not matched.
  std::optional<std::string> link_gap(core::AgentId writer, core::AgentId reader) const;
  wire::Matched matched_of(core::AgentId agent, const Participant& remote) const;
  bool alive(core::AgentId agent) const;
  std::optional<std::string> unready_because(core::AgentId agent) const;

  Participant self_;
  std::chrono::milliseconds lease_;
  std::map<core::AgentId, std::vector<std::string>> partitions_;  // each agent's command partitions
  std::map<core::AgentId, std::vector<core::AgentId>> mirrors_;   // the peers whose reports it reads
  std::map<core::AgentId, std::vector<core::AgentId>> readers_of_;  // the peers that read its reports
  std::mutex mutex_;
  std::map<Participant, core::AgentId> agent_of_;
  std::map<core::AgentId, Participant> participant_of_;
  std::map<core::AgentId, bool> status_alive_;
  std::map<core::AgentId, Clock::time_point> status_at_;  // its latest status
  std::map<core::AgentId, wire::MatchedBy> matched_;  // the agent's side, from its latest status
  std::set<std::pair<Participant, std::string>> command_readers_;  // reader's participant, writer's partition
  std::set<Participant> report_writers_;
  // The agents in service, each with the participant it is ready as: its
  // peer links were checked for that one. A restart (a new participant) and
  // a return from out of service are checked again.
  std::map<core::AgentId, Participant> ready_as_;
  std::uint64_t seq_{0};  // AgentLiveliness::seq
  std::map<core::AgentId, Clock::time_point> unready_since_;  // alive, not in service, since (overdue)
};

class ManagerNode final : public WireSink {
 public:
  static std::variant<std::unique_ptr<ManagerNode>, wire::NodeError> create(const wire::NodeOptions& options,
                                                                            const core::PlantConfig& cfg);
  ~ManagerNode() override;

  // Creates the readers; from now on samples are posted.
  void listen(PostEvent post);

  void command(const wire::Command& c) override;
  void request_status(const wire::RequestStatus& s) override;
  void forget_request(const wire::RequestStatus& s) override;
  void reply(const wire::UserReply& r) override;
  void snapshot(const wire::PlantSnapshot& s) override;

  wire::Node& node() { return *node_; }

 private:
  class StreamListener;
  class StatusListener;
  class CommandMatchListener;
  ManagerNode(std::unique_ptr<wire::Node> node, const core::PlantConfig& cfg);

  std::unique_ptr<wire::Node> node_;
  core::PlantConfig config_;
  wire::QosLimits limits_;
  std::map<core::AgentId, wire::Writer<wire::Command>> commands_;  // one per agent partition
  wire::Writer<wire::RequestStatus> statuses_;
  wire::Writer<wire::UserReply> replies_;
  wire::Writer<wire::PlantSnapshot> snapshots_;
  std::deque<wire::UserReply> recent_replies_;
  AgentDirectory agents_;
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners_;
  std::vector<std::unique_ptr<CommandMatchListener>> command_matches_;
  // Tells the agents whose statuses stopped (AgentDirectory::expire).
  std::jthread watchdog_;
};

}  // namespace mhm::manager_dds
