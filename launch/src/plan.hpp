#pragma once
// What mhm_launch starts for a plant: the manager, every agent the config
// implies (a linear element per column, every player, one carousel, one
// switching matrix) and, with a load, the load generator.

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
  std::optional<double> load_duration_s;     // mhm_loadgen --duration
  std::optional<std::string> workload;       // mhm_loadgen --workload
  bool with_manager{true};
};

std::vector<ProcessSpec> plant_processes(const core::PlantConfig& cfg, const LaunchOptions& o);

}  // namespace mhm::launch
