#include "mhm/clients/load_setup.hpp"

namespace mhm::clients {

std::variant<int, std::string> load_posts(int plant_posts, const sim::Workload& w) {
  if (!w.posts) return plant_posts;
  if (*w.posts > plant_posts) {
    const std::string n = std::to_string(*w.posts);
    return "workload " + w.source + " seats its users at " + n + " posts and the plant has " +
           std::to_string(plant_posts) + ": start the plant (and this, with --config) with --posts " + n +
           " (mhm_launch --workload does)";
  }
  return *w.posts;
}

}  // namespace mhm::clients
