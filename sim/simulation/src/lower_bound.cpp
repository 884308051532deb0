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

double least_total_mean_busy_s(std::vector<BoundJob> jobs, double speed) {
  if (!(speed > 0.0)) throw std::invalid_argument("mean busy: speed must be positive");
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const BoundJob& a, const BoundJob& b) { return a.release < b.release; });
  // (total work, remaining work) of the released jobs; least total first:
  // preemptive SPT on the original sizes, not on what remains.
  using Pending = std::pair<double, double>;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> pending;
  double now = 0.0;
  double sum = 0.0;
  std::size_t next = 0;
  // Mean busy time of a job run at `speed` over [t0, t1]: its share of work
  // times the mid-point of the interval.
  const auto busy = [&](double work, double t0, double t1) { return (t1 - t0) * speed / work * 0.5 * (t0 + t1); };
  while (next < jobs.size() || !pending.empty()) {
    if (pending.empty()) now = std::max(now, core::to_seconds(jobs[next].release));
    while (next < jobs.size() && core::to_seconds(jobs[next].release) <= now) {
      if (jobs[next].work_s > 0.0) pending.push({jobs[next].work_s, jobs[next].work_s});
      ++next;
    }
    if (pending.empty()) continue;
    auto [total, left] = pending.top();
    pending.pop();
    const double finish = now + left / speed;
    const double next_release = next < jobs.size() ? core::to_seconds(jobs[next].release) : finish;
    const double until = std::min(finish, next_release);
    sum += busy(total, now, until);
    if (until < finish) pending.push({total, left - (until - now) * speed});
    now = until;
  }
  return sum;
}

WaitBound wait_lower_bound(const std::vector<BoundRequest>& requests, int grippers, int players) {
  WaitBound b;
  if (requests.empty()) return b;
  std::vector<BoundJob> gripper_jobs, player_jobs;
  double loads = 0.0, occupancy = 0.0, alone = 0.0, arrivals = 0.0;
  for (const auto& r : requests) {
    gripper_jobs.push_back({r.arrival, r.gripper_work_s});
    alone += r.gripper_work_s;
    player_jobs.push_back({r.arrival, r.occupancy_s});
    loads += r.load_s;
    occupancy += r.occupancy_s;
    arrivals += core::to_seconds(r.arrival);
  }
  const double n = static_cast<double>(requests.size());
  // Gripper work: the fast machine's SRPT; each request's own work (its
  // steps run one after another); and the mean-busy-time relaxation
  // (completion >= mean busy time + work / 2 at unit speed).
  const double gripper_flow =
      std::max({alone, srpt_total_flow_s(gripper_jobs, grippers),
                least_total_mean_busy_s(gripper_jobs, grippers) + 0.5 * alone - arrivals});
  b.gripper_mean_s = (gripper_flow + loads) / n;
  // Players: load start = completion - occupancy = mean busy time -
  // occupancy / 2, since a player holds its disc without a break.
  const double player_start_delay =
      std::max({0.0, srpt_total_flow_s(player_jobs, players) - occupancy,
                least_total_mean_busy_s(player_jobs, players) - 0.5 * occupancy - arrivals});
  b.player_mean_s = (player_start_delay + loads) / n;
  b.binding = b.gripper_mean_s >= b.player_mean_s ? "gripper" : "player";
  b.mean_s = std::max(b.gripper_mean_s, b.player_mean_s);
  return b;
}

}  // namespace mhm::sim
