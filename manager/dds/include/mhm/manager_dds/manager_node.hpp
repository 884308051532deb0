#pragma once
// The manager's DDS side. Writers implement WireSink (called from the
// manager thread); reader listeners run on Fast DDS threads and only post
// events to the ManagerService queue.

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <variant>

#include <fastdds/dds/common/InstanceHandle.hpp>

#include "mhm/core/config.hpp"
#include "mhm/manager_dds/manager_service.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"

namespace mhm::manager_dds {

namespace dds = eprosima::fastdds::dds;
using PostEvent = std::function<void(ManagerEvent)>;

// Which agent a status writer or instance belongs to, learnt from its
// samples, so a liveliness change (which names only the writer) can be
// turned into an agent.
class AgentDirectory {
 public:
  // Returns true when the agent was not known alive before.
  bool saw(const dds::InstanceHandle_t& writer, core::AgentId agent);
  // The agents of a writer that lost liveliness; they are no longer alive.
  std::vector<core::AgentId> lost(const dds::InstanceHandle_t& writer);

 private:
  std::mutex mutex_;
  std::map<dds::InstanceHandle_t, core::AgentId> by_writer_;
  std::map<core::AgentId, bool> alive_;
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
  ManagerNode(std::unique_ptr<wire::Node> node, const core::PlantConfig& cfg);

  std::unique_ptr<wire::Node> node_;
  core::PlantConfig config_;
  wire::QosLimits limits_;
  wire::Writer<wire::Command> commands_;
  wire::Writer<wire::RequestStatus> statuses_;
  wire::Writer<wire::UserReply> replies_;
  wire::Writer<wire::PlantSnapshot> snapshots_;
  std::deque<wire::UserReply> recent_replies_;
  AgentDirectory agents_;
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners_;
};

}  // namespace mhm::manager_dds
