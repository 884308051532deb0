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
  std::optional<double> load_rate_per_min;   // mhm_loadgen --rate
  std::optional<double> load_duration_s;     // mhm_loadgen --duration; none: as long as the launch
  std::optional<std::string> workload;       // mhm_loadgen --workload
  std::optional<int> posts;                  // --posts for every process (the workload's)
  bool with_manager{true};
};

std::vector<ProcessSpec> plant_processes(const core::PlantConfig& cfg, const LaunchOptions& o);

// The name plant_processes gives the load generator: it is stopped first,
// while the manager can still answer its cancels.
inline constexpr const char* kLoadgenName = "loadgen";

}  // namespace mhm::launch
