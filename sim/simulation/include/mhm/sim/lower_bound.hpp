#pragma once
// A lower bound on the mean waiting time that no policy can beat on the same
// arrivals, even knowing the future (docs/RESULTS.md explains why it holds).
//
// Gripper relaxation: each request needs at least its unavoidable gripper
// work (pick, the least travel to any player that can reach it, place), and
// only then its load. Any schedule of C grippers can be emulated by one
// machine C times as fast (processor sharing), and on one machine preemptive
// SRPT minimises the sum of completion times for any release dates. So
// sum(wait) >= SRPT flow on the fast machine + sum(load). A request's steps
// also run one after another (pick, travel, place; a carousel hand-off is a
// chain too), so sum(wait) >= sum(gripper work) + sum(load) as well.
//
// Player relaxation: from load start to eject end a player is busy at least
// load + listening + eject. The real load start times form a feasible
// schedule of those jobs on P players; the same emulation argument bounds
// the sum of their completions by SRPT on one machine P times as fast, and
// wait_i >= completion_i - occupancy_i + load. The mean-busy-time
// relaxation below gives a second bound for both, much the stronger when
// jobs are long (a 40-minute listening).
//
// The larger of the two sums is the bound.

#include <string>
#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::sim {

struct BoundJob {
  core::TimeUs release{0};
  double work_s{0.0};
};

// Sum over jobs of (completion - release), seconds, under preemptive SRPT on
// one machine of the given speed: the least possible sum for these jobs.
double srpt_total_flow_s(std::vector<BoundJob> jobs, double speed);

// The least possible sum of mean busy times (the instant at which a job has
// received half of its work, averaged over its work) of these jobs on one
// preemptive machine of the given speed: the preemptive schedule that always
// runs the released job of least total work (Goemans 1997, the LP schedule
// of the mean-busy-time relaxation). A job processed at unit speed without a
// break over [S, S + p) has mean busy time S + p / 2; a schedule of P
// unit-speed machines is one of the fast machine (see above), so its sum of
// mean busy times is at least this.
double least_total_mean_busy_s(std::vector<BoundJob> jobs, double speed);

// One request that reached playing, as the bound needs it.
struct BoundRequest {
  core::TimeUs arrival{0};
  double gripper_work_s{0.0};  // unavoidable gripper work before it can be loaded
  double load_s{0.0};          // 0 when its disc was already loaded
  double occupancy_s{0.0};     // least time it holds a player: load + listening + eject
};

struct WaitBound {
  double mean_s{0.0};
  double gripper_mean_s{0.0};
  double player_mean_s{0.0};
  std::string binding;  // "gripper" or "player"
};

WaitBound wait_lower_bound(const std::vector<BoundRequest>& requests, int grippers, int players);

}  // namespace mhm::sim
