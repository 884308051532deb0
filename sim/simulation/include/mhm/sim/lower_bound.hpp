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
// Column relaxation: a disc on a shelf of column c can only be picked by
// gripper c, so that gripper alone (one unit-speed machine, not a share of a
// fast one) must do the column's part of each such request: reach the shelf
// from where it is when the request arrives, pick, carry to the nearest player
// or down to the carousel port, place. Between two such jobs it also has to
// come back from a player or the port to the next shelf (the setup). Per
// column, SRPT and the mean-busy-time bound on these jobs; the columns add up.
//
// The larger of the sums is the bound.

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

// Sum over jobs of (completion - release) on one unit-speed machine, each job
// j done at or after release_j + reach_s_j, and, unless it is the machine's
// first, at least setup_s_j after the previous one ends: the larger of
// preemptive SRPT and the mean-busy-time bound on the jobs stretched back by
// min(setup, reach) (the setup is done after the previous job ends, the reach
// after the release, and both may overlap), and the sum of reach + work.
struct SetupJob {
  core::TimeUs release{0};
  double reach_s{0.0};
  double setup_s{0.0};
  double work_s{0.0};
};
double one_machine_flow_s(const std::vector<SetupJob>& jobs);

// One request that reached playing, as the bound needs it.
struct BoundRequest {
  core::TimeUs arrival{0};
  double gripper_work_s{0.0};  // unavoidable gripper work before it can be loaded
  // The least time the request's gripper needs to reach the disc from where it
  // is at the arrival (counted in every relaxation that uses it).
  double reach_s{0.0};
  // Column relaxation, when the disc is on a shelf: the column whose gripper
  // alone can pick it (-1 otherwise), that gripper's part of the work (pick,
  // least travel to a player or the port, place) and the least travel from
  // any player or the port back to the shelf.
  int column{-1};
  double column_work_s{0.0};
  double setup_s{0.0};
  double load_s{0.0};       // 0 when its disc was already loaded
  double occupancy_s{0.0};  // least time it holds a player: load + listening + eject
};

struct WaitBound {
  double mean_s{0.0};
  double gripper_mean_s{0.0};
  double player_mean_s{0.0};
  std::string binding;  // "gripper" or "player"
};

WaitBound wait_lower_bound(const std::vector<BoundRequest>& requests, int grippers, int players);

}  // namespace mhm::sim
