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
Participant plain(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  Participant p;
  std::copy(std::begin(prefix.value), std::end(prefix.value), p.begin());
  return p;
}
Participant participant_of(const dds::InstanceHandle_t& endpoint) {
  return plain(eprosima::fastrtps::rtps::iHandle2GUID(endpoint).guidPrefix);
}
MatchedBy plain(const wire::MatchedBy& matched) {
  MatchedBy out;
  for (const auto& [p, m] : matched) out[plain(p)] = m;
  return out;
}
}  // namespace

// A command writer's matches: which agents can hear the commands of its partition.
class ManagerNode::CommandMatchListener final : public dds::DataWriterListener {
 public:
  CommandMatchListener(PostEvent post, core::AgentId partition) : post_(std::move(post)), partition_(partition) {}
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
    post_(CommandReaderMatch{participant_of(status.last_subscription_handle), partition_,
                             status.current_count_change > 0});
  }

 private:
  PostEvent post_;
  core::AgentId partition_;
};

// User requests of one role's partition: each posted with that role.
class ManagerNode::RequestListener final : public dds::DataReaderListener {
 public:
  RequestListener(PostEvent post, Role role) : post_(std::move(post)), role_(role) {}
  void on_data_available(dds::DataReader* reader) override {
    for (wire::UserRequest& r : wire::Reader<wire::UserRequest>(reader).take()) post_(RoleRequest{std::move(r), role_});
  }

 private:
  PostEvent post_;
  Role role_;
};

// Commands' reports and hints: take every sample and post it.
class ManagerNode::StreamListener final : public dds::DataReaderListener {
 public:
  explicit StreamListener(PostEvent post) : post_(std::move(post)) {}
  void on_data_available(dds::DataReader* reader) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    if (topic == wire::topics::kReport) {
      take<wire::Report>(reader);
    } else {
      take<wire::Hint>(reader);
    }
  }
  void on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& status) override {
    if (reader->get_topicdescription()->get_name() != wire::topics::kReport) return;
    post_(ReportWriterMatch{participant_of(status.last_publication_handle), status.current_count_change > 0});
  }

 private:
  template <class T>
  void take(dds::DataReader* reader) {
    for (T& sample : wire::Reader<T>(reader).take()) post_(std::move(sample));
  }
  PostEvent post_;
};

// Agent status: a sample says the agent is there; its writer removed (an
// orderly stop) says it is not. A lost DDS liveliness is not posted: a
// starved host loses it too, and silence is the AgentDirectory's to judge.
class ManagerNode::StatusListener final : public dds::DataReaderListener {
 public:
  StatusListener(PostEvent post, const core::PlantConfig& cfg) : post_(std::move(post)), config_(cfg) {}

  void on_data_available(dds::DataReader* reader) override {
    wire::AgentStatus sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        seen(std::move(sample), info);
      } else if (info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) {
        post_(StatusLost{participant_of(info.publication_handle)});
      }
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change < 0) post_(StatusLost{participant_of(status.last_publication_handle)});
  }

 private:
  void seen(wire::AgentStatus s, const dds::SampleInfo& info) {
    wire::AgentRef ref;
    ref.kind(s.kind());
    ref.index(s.index());
    const auto agent = wire::from_wire(ref, config_);
    if (const auto* id = wire::value(agent)) {
      MatchedBy matched = plain(wire::matches_of(s));
      post_(StatusHeard{participant_of(info.publication_handle), *id, std::move(matched), std::move(s)});
    } else {
      spdlog::warn("ignored a malformed agent status: {}", wire::error(agent));
    }
  }

  PostEvent post_;
  const core::PlantConfig& config_;
};

std::variant<std::unique_ptr<ManagerNode>, wire::NodeError> ManagerNode::create(const wire::NodeOptions& options,
                                                                                const core::PlantConfig& cfg) {
  auto made = wire::Node::create(options);
  if (auto* err = std::get_if<wire::NodeError>(&made)) return *err;
  return std::unique_ptr<ManagerNode>(new ManagerNode(std::get<std::unique_ptr<wire::Node>>(std::move(made)), cfg));
}

ManagerNode::ManagerNode(std::unique_ptr<wire::Node> node, const core::PlantConfig& cfg)
    : node_(std::move(node)), config_(cfg), limits_(wire::limits_for(cfg)) {
  statuses_ =
      node_->writer<wire::RequestStatus>(wire::topics::kRequestStatus, wire::qos::request_status_writer(limits_));
  replies_ = node_->writer<wire::UserReply>(wire::topics::kUserReply, wire::qos::user_reply_writer(limits_));
  snapshots_ = node_->writer<wire::PlantSnapshot>(wire::topics::kPlantState, wire::qos::snapshot_writer());
}

// The Node deletes the readers, the listeners must outlive them.
ManagerNode::~ManagerNode() { node_.reset(); }

Participant ManagerNode::self() const { return plain(node_->participant()->guid().guidPrefix); }

void ManagerNode::listen(PostEvent post) {
  // A writer per agent partition: a command reaches its agent (and the
  // peers that watch it for an interlock), not the whole plant.
  for (const core::AgentId a : all_agents(config_)) {
    auto& listener = command_matches_.emplace_back(std::make_unique<CommandMatchListener>(post, a));
    commands_[a] = node_->writer<wire::Command>(wire::topics::kCommand, wire::qos::stream_writer(), listener.get(),
                                                wire::partition_of(a));
  }
  auto streams = std::make_unique<StreamListener>(post);
  node_->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), streams.get(), wire::kEveryAgent);
  // A reader per role's partition tells the manager the role of each
  // request (protocol.hpp); the default partition is a kiosk's.
  for (const Role role : kRoles) {
    auto& listener = listeners_.emplace_back(std::make_unique<RequestListener>(post, role));
    node_->reader<wire::UserRequest>(wire::topics::kUserRequest, wire::qos::stream_reader(), listener.get(),
                                     request_partition(role));
  }
  auto& unroled = listeners_.emplace_back(std::make_unique<RequestListener>(post, Role::Kiosk));
  node_->reader<wire::UserRequest>(wire::topics::kUserRequest, wire::qos::stream_reader(), unroled.get());
  node_->reader<wire::Hint>(wire::topics::kHint, wire::qos::stream_reader(), streams.get());
  auto status = std::make_unique<StatusListener>(post, config_);
  node_->reader<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_reader(limits_), status.get(),
                                   wire::kEveryAgent);
  listeners_.push_back(std::move(streams));
  listeners_.push_back(std::move(status));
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
