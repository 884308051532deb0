#pragma once
// The manager's DDS side. Writers implement WireSink (called from the
// manager thread); reader and writer listeners run on Fast DDS threads and
// only post events to the ManagerService queue: samples, and the facts the
// AgentDirectory judges from (a status heard, a match changed), with their
// GUIDs made plain Participants.

#include <deque>
#include <functional>
#include <map>
#include <memory>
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
  // The manager's own participant, as the AgentDirectory knows it.
  Participant self() const;

 private:
  class StreamListener;
  class RequestListener;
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
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners_;
  std::vector<std::unique_ptr<CommandMatchListener>> command_matches_;
};

}  // namespace mhm::manager_dds
