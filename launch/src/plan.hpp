#pragma once
// What mhm_launch starts for a plant: the manager, every agent the config
// implies (a linear element per column, every player, one carousel, one
// switching matrix) and, with a load, the load generator. A workload's posts
// reach every process that reads the plant (--posts), as mhm_sim gives them
// to its plant.

#include <optional>
#include <string>
#include <vector>

#include "children.hpp"
#include "mhm/core/config.hpp"

namespace mhm::launch {

struct LaunchOptions {
  std::string plant_file;
  std::string bin_dir;
  int domain{0};
  std::string transport{"udp"};
  double time_scale{1.0};
  std::optional<double> load_rate_per_min;  // mhm_loadgen --rate
  std::optional<double> load_duration_s;    // mhm_loadgen --duration; none: as long as the launch
  std::optional<std::string> workload;      // mhm_loadgen --workload
  std::optional<int> posts;                 // --posts for every process (the workload's)
  // Where the plant keeps its state between launches: the manager's store
  // (--db DIR/mhm.db) and each simulated device's own record (--state-file),
  // so a new launch finds every disc where the last one left it.
  std::optional<std::string> state_dir;
  bool with_manager{true};
  // --verbose for every agent: a line per action's end.
  bool verbose{false};
  // mhm_dashboard --http PORT, served on loopback (dashboard/).
  std::optional<int> dashboard_port;
  // Discovery without multicast, passed to every process: --peer lists or a
  // Discovery Server's ADDR:PORT.
  std::vector<std::string> peers;
  std::string discovery_server;
  // DDS Security for every process (--security DIR): the manager and each
  // agent prove the identity of their name, the dashboard a viewer's and an
  // operator's, the load generator a kiosk's (launch/make-pki.sh makes them).
  std::string security;
  // Each process joins the domain this much after the one before it
  // (--join-delay-ms): a secured plant authenticates in turns. 0: all at once.
  int join_gap_ms{0};
  // Start fast-discovery-server (id 0) on discovery_server's address first.
  std::string discovery_server_binary;  // empty: do not start one
  // Only the processes whose names start with one of these (a board's share
  // of the plant: "linear_element", "player/3"); empty: all.
  std::vector<std::string> only;
};

std::vector<ProcessSpec> plant_processes(const core::PlantConfig& cfg, const LaunchOptions& o);
// The state file of an agent process in `state_dir` ("linear_element/2" -> linear_element_2.state).
std::string state_file(const std::string& state_dir, const std::string& process_name);

// The name plant_processes gives the load generator: it is stopped first,
// while the manager can still answer its cancels.
inline constexpr const char* kLoadgenName = "loadgen";
inline constexpr const char* kDashboardName = "dashboard";
inline constexpr const char* kDiscoveryServerName = "discovery_server";
// A secured plant's join gap (LaunchOptions::join_gap_ms): the default plant
// joined in turns this far apart came up in 12.5-29.9 s on a 2-core host,
// against 78-118 s all at once (docs/RESULTS.md, "Security", with its command).
inline constexpr int kSecuredJoinGapMs = 300;

}  // namespace mhm::launch
