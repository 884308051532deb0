#pragma once
// What mhm_loadgen takes from its workload beside the arrivals, as mhm_sim
// does (the clientele is sim::Clientele).

#include <string>
#include <variant>

#include "mhm/sim/workload.hpp"

namespace mhm::clients {

// The posts the users sit at: the workload's when it sets them, else the
// plant's. mhm_sim gives its plant the workload's posts (sim::plant_for); a
// running plant cannot be given more, so one with fewer posts than the
// workload's is an error that says how to start it (--posts N everywhere,
// which mhm_launch --workload does). One with more keeps the extra free.
std::variant<int, std::string> load_posts(int plant_posts, const sim::Workload& w);

}  // namespace mhm::clients
