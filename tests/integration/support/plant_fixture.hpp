#pragma once
// The whole plant as real processes for one test: the 22 agents and
// mhm_manager on a domain of the test's own, UDP on loopback, time scaled.
// The test talks to the manager through mhm_client (in process) or the real
// mhmctl binary, and reads the agents' own truth from mhm/agent_status.
// Every process is gone when the Plant goes (ProcessGroup).

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "mhm/clients/manager_client.hpp"
#include "mhm/core/config.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/core/requests.hpp"
#include "process_group.hpp"

namespace mhm::testing {

using Clock = std::chrono::steady_clock;

struct PlantOptions {
  double time_scale{50.0};
  // Changes to launch/plant.yaml for this test (limits, housekeeper...).
  std::function<void(YAML::Node&)> edit_config;
  // Extra arguments of mhm_manager (e.g. --db FILE), and of every agent.
  std::vector<std::string> manager_args;
  std::vector<std::string> agent_args;
  // Each agent keeps its own record in a --state-file in the test's folder,
  // so a killed agent restarts knowing what it holds.
  bool agent_state_files{false};
};

class Plant {
 public:
  Plant(const std::string& test_name, PlantOptions options = {});
  ~Plant();

  // Starts every process and waits until every agent's status is in and
  // the manager has every agent in service (its snapshot says so). Empty on success, else what went wrong.
  std::string start(std::chrono::seconds timeout = std::chrono::seconds(20));
  double discovery_s() const { return discovery_s_; }

  int domain() const { return domain_; }
  double time_scale() const { return options_.time_scale; }
  const core::PlantConfig& config() const { return config_; }
  clients::ManagerClient& client() { return *client_; }
  ProcessGroup& processes() { return processes_; }
  // Starts a process of the plant again ("manager", "linear_element_2"...),
  // with the arguments it was first started with.
  void relaunch(const std::string& name, const std::vector<std::string>& extra_args = {});
  const std::string& dir() const { return dir_; }

  // Accepted request id, or the rejection (code and reason) of a play.
  std::variant<std::uint64_t, core::Rejection> play(const std::string& user, int post, int disc);
  std::variant<std::uint64_t, core::Rejection> stop(const std::string& user);
  // The request's status once it is in `state` or final; nullopt on timeout.
  std::optional<wire::RequestStatus> wait_for(std::uint64_t id, core::RequestState state,
                                              std::chrono::seconds timeout = std::chrono::seconds(20));

  // mhmctl with this plant's domain and transport.
  CommandResult mhmctl(const std::vector<std::string>& args);

  // A snapshot published after this call.
  std::optional<wire::PlantSnapshot> fresh_snapshot(std::chrono::seconds timeout = std::chrono::seconds(5));
  // The agents' own truth: every agent's last status adopted into an empty plant.
  core::PlantState agents_truth();
  std::size_t agents_seen();

 private:
  class TruthReader;
  std::variant<std::uint64_t, core::Rejection> result_of(const wire::UserRequest& r);

  PlantOptions options_;
  int domain_;
  std::string dir_;
  std::string config_path_;
  core::PlantConfig config_;
  ProcessGroup processes_;
  std::unique_ptr<clients::ManagerClient> client_;
  std::unique_ptr<TruthReader> truth_;
  std::map<std::string, std::pair<std::string, std::vector<std::string>>> launched_;
  double discovery_s_{0.0};
};

// Where two plant states disagree about discs, one line per disc (empty when equal).
std::string disc_differences(const core::PlantState& believed, const core::PlantState& truth);
// The manager's belief from a snapshot, as a plant state of the config's shape.
core::PlantState believed_state(const wire::PlantSnapshot& s, const core::PlantConfig& cfg);

}  // namespace mhm::testing
