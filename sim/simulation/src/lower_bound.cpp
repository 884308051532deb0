#include "mhm/sim/lower_bound.hpp"

#include <algorithm>
#include <queue>
#include <stdexcept>

namespace mhm::sim {

double srpt_total_flow_s(std::vector<BoundJob> jobs, double speed) {
  if (!(speed > 0.0)) throw std::invalid_argument("srpt: speed must be positive");
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const BoundJob& a, const BoundJob& b) { return a.release < b.release; });
  // (remaining work, release) of the jobs released and not done; least first.
  using Pending = std::pair<double, double>;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> pending;
  double now = 0.0;
  double flow = 0.0;
  std::size_t next = 0;
  while (next < jobs.size() || !pending.empty()) {
    if (pending.empty()) now = std::max(now, core::to_seconds(jobs[next].release));
    while (next < jobs.size() && core::to_seconds(jobs[next].release) <= now) {
      pending.push({jobs[next].work_s, core::to_seconds(jobs[next].release)});
      ++next;
    }
    auto [work, release] = pending.top();
    pending.pop();
    const double finish = now + work / speed;
    const double next_release = next < jobs.size() ? core::to_seconds(jobs[next].release) : finish;
    if (finish <= next_release) {
      now = finish;
      flow += finish - release;
    } else {
      // Preempted at the next release; the shortest job may change.
      pending.push({work - (next_release - now) * speed, release});
      now = next_release;
    }
  }
  return flow;
}

WaitBound wait_lower_bound(const std::vector<BoundRequest>& requests, int grippers, int players) {
  WaitBound b;
  if (requests.empty()) return b;
  std::vector<BoundJob> gripper_jobs, player_jobs;
  double loads = 0.0, occupancy = 0.0, alone = 0.0;
  for (const auto& r : requests) {
    gripper_jobs.push_back({r.arrival, r.gripper_work_s});
    alone += r.gripper_work_s;
    player_jobs.push_back({r.arrival, r.occupancy_s});
    loads += r.load_s;
    occupancy += r.occupancy_s;
  }
  const double n = static_cast<double>(requests.size());
  // Its steps run one after another, so no request is done faster than its
  // own work, whatever the fast machine could do.
  b.gripper_mean_s = (std::max(alone, srpt_total_flow_s(gripper_jobs, grippers)) + loads) / n;
  b.player_mean_s =
      std::max(loads, srpt_total_flow_s(player_jobs, players) - occupancy + loads) / n;
  b.binding = b.gripper_mean_s >= b.player_mean_s ? "gripper" : "player";
  b.mean_s = std::max(b.gripper_mean_s, b.player_mean_s);
  return b;
}

}  // namespace mhm::sim
