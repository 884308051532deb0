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

double one_machine_flow_s(const std::vector<SetupJob>& jobs) {
  // Job j is stretched back by pre = min(setup, reach): released at
  // arrival + reach - pre with work pre + work. The stretched jobs never
  // overlap (the setup follows the previous job's end, the reach the
  // arrival), so the one-machine bounds apply to them.
  std::vector<BoundJob> stretched;
  double own = 0.0, work = 0.0, arrivals = 0.0, stretched_releases = 0.0;
  for (const auto& j : jobs) {
    const double pre = std::min(j.setup_s, j.reach_s);
    stretched.push_back({j.release + core::from_seconds(j.reach_s - pre), pre + j.work_s});
    own += j.reach_s + j.work_s;
    work += pre + j.work_s;
    arrivals += core::to_seconds(j.release);
    stretched_releases += core::to_seconds(stretched.back().release);
  }
  return std::max({own, srpt_total_flow_s(stretched, 1.0) + stretched_releases - arrivals,
                   least_total_mean_busy_s(stretched, 1.0) + 0.5 * work - arrivals});
}

WaitBound wait_lower_bound(const std::vector<BoundRequest>& requests, int grippers, int players) {
  WaitBound b;
  if (requests.empty()) return b;
  std::vector<BoundJob> gripper_jobs, player_jobs;
  std::vector<std::vector<SetupJob>> by_column(static_cast<std::size_t>(std::max(0, grippers)));
  double loads = 0.0, occupancy = 0.0, alone = 0.0, arrivals = 0.0, reaches = 0.0, off_columns = 0.0;
  for (const auto& r : requests) {
    // The reach is done after the arrival: the job is released that much later.
    gripper_jobs.push_back({r.arrival + core::from_seconds(r.reach_s), r.gripper_work_s});
    alone += r.reach_s + r.gripper_work_s;
    reaches += r.reach_s;
    if (r.column >= 0 && r.column < grippers)
      by_column[static_cast<std::size_t>(r.column)].push_back({r.arrival, r.reach_s, r.setup_s, r.column_work_s});
    else
      off_columns += r.reach_s + r.gripper_work_s;
    player_jobs.push_back({r.arrival, r.occupancy_s});
    loads += r.load_s;
    occupancy += r.occupancy_s;
    arrivals += core::to_seconds(r.arrival);
  }
  // Every shelf job on its own column's gripper; the others at their own work.
  double columns_flow = off_columns;
  for (const auto& jobs : by_column) columns_flow += one_machine_flow_s(jobs);
  const double n = static_cast<double>(requests.size());
  // Gripper work: the fast machine's SRPT; each request's own work (its
  // steps run one after another); the mean-busy-time relaxation
  // (completion >= mean busy time + work / 2 at unit speed); and the
  // columns one by one. Jobs on the fast machine are released after their
  // reach, so their flow from the arrival is that much longer.
  const double gripper_flow =
      std::max({alone, columns_flow, srpt_total_flow_s(gripper_jobs, grippers) + reaches,
                least_total_mean_busy_s(gripper_jobs, grippers) + 0.5 * (alone - reaches) - arrivals});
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
