#include "mhm/manager_dds/manager_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "mhm/manager_dds/protocol.hpp"
#include "mhm/wire/convert.hpp"
#include "mhm/manager_dds/snapshot.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"

namespace mhm::manager_dds {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {
eprosima::fastrtps::rtps::GuidPrefix_t participant_of(const dds::InstanceHandle_t& endpoint) {
  return eprosima::fastrtps::rtps::iHandle2GUID(endpoint).guidPrefix;
}
}  // namespace

AgentDirectory::AgentDirectory(const core::PlantConfig& cfg, const Participant& self, std::chrono::milliseconds lease)
    : self_(self), lease_(lease) {
  std::map<std::string, core::AgentId> by_partition;
  for (const core::AgentId a : all_agents(cfg)) by_partition[wire::partition_of(a).front()] = a;
  for (const core::AgentId a : all_agents(cfg)) {
    partitions_[a] = wire::command_partitions(a, cfg);
    mirrors_[a];  // none for a switching matrix
    readers_of_[a];
  }
  for (const core::AgentId a : all_agents(cfg)) {
    for (const auto& peer : wire::peer_partitions(a, cfg)) {
      mirrors_[a].push_back(by_partition.at(peer));
      readers_of_[by_partition.at(peer)].push_back(a);
    }
  }
}

std::vector<AgentLiveliness> AgentDirectory::saw_status(const dds::InstanceHandle_t& writer, core::AgentId agent,
                                                        const wire::AgentStatus& status, Clock::time_point at) {
  return saw_status(participant_of(writer), agent, wire::matches_of(status), at);
}

std::vector<AgentLiveliness> AgentDirectory::saw_status(const Participant& p, core::AgentId agent,
                                                        wire::Matched heard, Clock::time_point at) {
  return saw_status(p, agent, wire::MatchedBy{{self_, heard}}, at);
}

std::vector<AgentLiveliness> AgentDirectory::saw_status(const Participant& p, core::AgentId agent,
                                                        wire::MatchedBy matched, Clock::time_point at) {
  std::lock_guard lock(mutex_);
  if (const auto old = participant_of_.find(agent); old != participant_of_.end() && old->second != p) {
    agent_of_.erase(old->second);  // the agent restarted as a new participant
  }
  agent_of_[p] = agent;
  participant_of_[agent] = p;
  status_alive_[agent] = true;
  status_at_[agent] = at;
  matched_[agent] = std::move(matched);
  return changes();
}

void AgentDirectory::excuse(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  for (const auto& [agent, alive] : status_alive_)
    if (alive) status_at_[agent] = std::max(status_at_[agent], now);
}

std::vector<AgentLiveliness> AgentDirectory::expire(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  for (auto& [agent, alive] : status_alive_) {
    if (alive && now - status_at_.at(agent) > lease_) alive = false;
  }
  return changes();
}

std::vector<AgentLiveliness> AgentDirectory::status_lost(const dds::InstanceHandle_t& writer) {
  std::lock_guard lock(mutex_);
  if (const auto it = agent_of_.find(participant_of(writer)); it != agent_of_.end()) status_alive_[it->second] = false;
  return changes();
}

std::vector<AgentLiveliness> AgentDirectory::command_reader(const dds::InstanceHandle_t& reader,
                                                            core::AgentId partition, bool matched) {
  return command_reader(participant_of(reader), partition, matched);
}

std::vector<AgentLiveliness> AgentDirectory::command_reader(const Participant& p, core::AgentId partition,
                                                            bool matched) {
  std::lock_guard lock(mutex_);
  if (matched) command_readers_.insert({p, core::to_string(partition)});
  else command_readers_.erase({p, core::to_string(partition)});
  return changes();
}

std::vector<AgentLiveliness> AgentDirectory::report_writer(const dds::InstanceHandle_t& writer, bool matched) {
  return report_writer(participant_of(writer), matched);
}

std::vector<AgentLiveliness> AgentDirectory::report_writer(const Participant& p, bool matched) {
  std::lock_guard lock(mutex_);
  if (matched) report_writers_.insert(p);
  else report_writers_.erase(p);
  return changes();
}

std::vector<AgentLiveliness> AgentDirectory::changes() {
  std::vector<AgentLiveliness> changed;
  for (const auto& entry : status_alive_) {
    const core::AgentId agent = entry.first;
    const bool ready = !unready_because(agent);
    const bool was = ready_as_.count(agent) > 0;
    if (ready != was) changed.push_back({agent, ready, ++seq_});
    if (ready) ready_as_[agent] = participant_of_.at(agent);
    else ready_as_.erase(agent);
  }
  return changed;
}

// Peers not alive are not waited for: they wait for the links when they
// come. While it stays ready as the participant it was linked as, the peer
// links are not checked again (a peer that comes later waits for them
// itself); out of service even once, or restarted, they are.
std::optional<std::string> AgentDirectory::unready_because(core::AgentId agent) const {
  if (!alive(agent)) return "no status within its lease";
  const Participant& p = participant_of_.at(agent);
  const auto& partitions = partitions_.at(agent);
  for (const auto& w : partitions)
    if (command_readers_.count({p, w}) == 0) return "the manager's writer of " + w + " commands has not matched it";
  if (report_writers_.count(p) == 0) return "the manager's report reader has not matched its report writer";
  const wire::Matched heard = matched_of(agent, self_);
  if (heard.command_writers < partitions.size())
    return "its command reader has matched " + std::to_string(heard.command_writers) + " of the manager's " +
           std::to_string(partitions.size()) + " command writers";
  if (heard.report_readers == 0) return "its report writer has not matched the manager's report reader";
  if (const auto as = ready_as_.find(agent); as != ready_as_.end() && as->second == p) return std::nullopt;
  for (const core::AgentId peer : mirrors_.at(agent))
    if (alive(peer))
      if (auto gap = link_gap(peer, agent)) return "the reports of " + core::to_string(peer) + " do not reach it: " + *gap;
  for (const core::AgentId peer : readers_of_.at(agent))
    if (alive(peer))
      if (auto gap = link_gap(agent, peer)) return "its reports do not reach " + core::to_string(peer) + ": " + *gap;
  return std::nullopt;
}

std::vector<std::string> AgentDirectory::overdue(Clock::time_point now, Clock::duration after) {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [agent, alive] : status_alive_) {
    const bool waiting = alive && ready_as_.count(agent) == 0;
    if (!waiting) {
      unready_since_.erase(agent);
      continue;
    }
    auto [since, fresh] = unready_since_.try_emplace(agent, now);
    if (fresh || now - since->second < after) continue;
    since->second = now;  // told again only `after` later
    out.push_back(core::to_string(agent) + " is alive but not in service: " + unready_because(agent).value_or("?"));
  }
  return out;
}

wire::Matched AgentDirectory::matched_of(core::AgentId agent, const Participant& remote) const {
  const auto by = matched_.find(agent);
  if (by == matched_.end()) return {};
  const auto it = by->second.find(remote);
  return it == by->second.end() ? wire::Matched{} : it->second;
}

bool AgentDirectory::alive(core::AgentId agent) const {
  const auto it = status_alive_.find(agent);
  return it != status_alive_.end() && it->second;
}

std::optional<std::string> AgentDirectory::link_gap(core::AgentId writer, core::AgentId reader) const {
  const bool writer_end = matched_of(writer, participant_of_.at(reader)).report_readers > 0;
  const bool reader_end = matched_of(reader, participant_of_.at(writer)).report_writers > 0;
  if (writer_end && reader_end) return std::nullopt;
  if (writer_end) return std::string("the reader's end is not matched yet");
  if (reader_end) return std::string("the writer's end is not matched yet");
  return std::string("neither end is matched yet");
}

// A command writer's matches: which agents can hear the commands of its partition.
class ManagerNode::CommandMatchListener final : public dds::DataWriterListener {
 public:
  CommandMatchListener(PostEvent post, AgentDirectory& agents, core::AgentId partition)
      : post_(std::move(post)), agents_(agents), partition_(partition) {}
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
    for (const auto& change :
         agents_.command_reader(status.last_subscription_handle, partition_, status.current_count_change > 0)) {
      post_(change);
    }
  }

 private:
  PostEvent post_;
  AgentDirectory& agents_;
  core::AgentId partition_;
};

// Commands' reports and user requests: take every sample and post it.
class ManagerNode::StreamListener final : public dds::DataReaderListener {
 public:
  StreamListener(PostEvent post, AgentDirectory& agents) : post_(std::move(post)), agents_(agents) {}
  void on_data_available(dds::DataReader* reader) override {
    if (reader->get_topicdescription()->get_name() == wire::topics::kReport) {
      take<wire::Report>(reader);
    } else {
      take<wire::UserRequest>(reader);
    }
  }
  void on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& status) override {
    if (reader->get_topicdescription()->get_name() != wire::topics::kReport) return;
    for (const auto& change : agents_.report_writer(status.last_publication_handle, status.current_count_change > 0)) {
      post_(change);
    }
  }

 private:
  template <class T>
  void take(dds::DataReader* reader) {
    for (T& sample : wire::Reader<T>(reader).take()) post_(std::move(sample));
  }
  PostEvent post_;
  AgentDirectory& agents_;
};

// Agent status: a sample says the agent is there; a lost liveliness or a
// writer gone says it is not.
class ManagerNode::StatusListener final : public dds::DataReaderListener {
 public:
  StatusListener(PostEvent post, const core::PlantConfig& cfg, AgentDirectory& agents)
      : post_(std::move(post)), config_(cfg), agents_(agents) {}

  void on_data_available(dds::DataReader* reader) override {
    wire::AgentStatus sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        seen(sample, info);
      } else {
        writer_gone(info.publication_handle);
      }
    }
  }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0) writer_gone(status.last_publication_handle);
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change < 0) writer_gone(status.last_publication_handle);
  }

 private:
  void seen(const wire::AgentStatus& s, const dds::SampleInfo& info) {
    wire::AgentRef ref;
    ref.kind(s.kind());
    ref.index(s.index());
    const auto agent = wire::from_wire(ref, config_);
    if (const auto* id = wire::value(agent)) {
      post_(s);  // the agent's truth, for a restart and an audit
      for (const auto& change : agents_.saw_status(info.publication_handle, *id, s, AgentDirectory::Clock::now()))
        post_(change);
    } else {
      spdlog::warn("ignored a malformed agent status: {}", wire::error(agent));
    }
  }
  void writer_gone(const dds::InstanceHandle_t& writer) {
    for (const auto& change : agents_.status_lost(writer)) post_(change);
  }

  PostEvent post_;
  const core::PlantConfig& config_;
  AgentDirectory& agents_;
};

std::variant<std::unique_ptr<ManagerNode>, wire::NodeError> ManagerNode::create(const wire::NodeOptions& options,
                                                                               const core::PlantConfig& cfg) {
  auto made = wire::Node::create(options);
  if (auto* err = std::get_if<wire::NodeError>(&made)) return *err;
  return std::unique_ptr<ManagerNode>(new ManagerNode(std::get<std::unique_ptr<wire::Node>>(std::move(made)), cfg));
}

ManagerNode::ManagerNode(std::unique_ptr<wire::Node> node, const core::PlantConfig& cfg)
    : node_(std::move(node)), config_(cfg), limits_(wire::limits_for(cfg)),
      agents_(cfg, node_->participant()->guid().guidPrefix, limits_.liveliness_lease) {
  statuses_ = node_->writer<wire::RequestStatus>(wire::topics::kRequestStatus,
                                                 wire::qos::request_status_writer(limits_));
  replies_ = node_->writer<wire::UserReply>(wire::topics::kUserReply, reply_writer_qos(limits_));
  snapshots_ = node_->writer<wire::PlantSnapshot>(wire::topics::kPlantState, wire::qos::snapshot_writer());
}

// The watchdog posts too; the Node deletes the readers, the listeners must outlive them.
ManagerNode::~ManagerNode() {
  watchdog_ = {};
  node_.reset();
}

void ManagerNode::listen(PostEvent post) {
  // A writer per agent partition: a command reaches its agent (and the
  // peers that watch it for an interlock), not the whole plant.
  for (const core::AgentId a : all_agents(config_)) {
    auto& listener = command_matches_.emplace_back(std::make_unique<CommandMatchListener>(post, agents_, a));
    commands_[a] = node_->writer<wire::Command>(wire::topics::kCommand, wire::qos::stream_writer(), listener.get(),
                                                wire::partition_of(a));
  }
  auto streams = std::make_unique<StreamListener>(post, agents_);
  node_->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), streams.get(), wire::kEveryAgent);
  node_->reader<wire::UserRequest>(wire::topics::kUserRequest, wire::qos::stream_reader(), streams.get());
  auto status = std::make_unique<StatusListener>(post, config_, agents_);
  node_->reader<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_reader(limits_),
                                   status.get(), wire::kEveryAgent);
  listeners_.push_back(std::move(streams));
  listeners_.push_back(std::move(status));
  // A fortieth of the lease: a death is told at most that late.
  const auto every = std::max<std::chrono::milliseconds>(limits_.liveliness_lease / 40, std::chrono::milliseconds(5));
  watchdog_ = std::jthread([this, post, every](std::stop_token stop) {
    auto due = AgentDirectory::Clock::now() + every;
    while (!stop.stop_requested()) {
      std::this_thread::sleep_until(due);
      const auto now = AgentDirectory::Clock::now();
      // Woken half a lease late: this process stalled, not the agents.
      if (now - due > limits_.liveliness_lease / 2) agents_.excuse(now);
      for (const auto& change : agents_.expire(now)) post(change);
      // An agent that stays out of service for a missing link says which.
      for (const auto& why : agents_.overdue(now, std::chrono::seconds(5))) spdlog::warn("{}", why);
      due = now + every;
    }
  });
}

void ManagerNode::command(const wire::Command& c) {
  const auto agent = wire::from_wire(c.agent(), config_);
  const auto* id = wire::value(agent);
  const auto it = id ? commands_.find(*id) : commands_.end();
  if (it == commands_.end()) {
    spdlog::error("command {} is for no agent of the plant", c.action_id());
    return;
  }
  if (!it->second.write(c)) spdlog::error("command {} could not be written", c.action_id());
}

void ManagerNode::request_status(const wire::RequestStatus& s) {
  if (!statuses_.write(s)) spdlog::error("status of request {} could not be written", s.id());
}

void ManagerNode::forget_request(const wire::RequestStatus& s) { statuses_.unregister(s); }

void ManagerNode::reply(const wire::UserReply& r) {
  if (!replies_.write(r)) spdlog::error("reply to {}#{} could not be written", r.client().to_string(), r.seq());
  // Replies are keyed (client, seq): free the oldest long before the limit.
  recent_replies_.push_back(r);
  if (recent_replies_.size() > static_cast<std::size_t>(limits_.replies / 2)) {
    replies_.unregister(recent_replies_.front());
    recent_replies_.pop_front();
  }
}

void ManagerNode::snapshot(const wire::PlantSnapshot& s) {
  if (!snapshots_.write(s)) spdlog::warn("plant snapshot could not be written");
}

}  // namespace mhm::manager_dds
