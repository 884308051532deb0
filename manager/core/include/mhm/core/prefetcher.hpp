#pragma once
// The prefetcher: what the manager does with browsing hints. While a
// column is idle (no request waiting for its gripper, nothing of its own
// left to start), the disc of its newest live hint is fetched ahead onto a
// free player of its column and loaded, paused: a request for it then only
// needs play and connect. The column always keeps `hints.reserve_players`
// players free for real requests, so a busy library (every player taken,
// requests queued) ignores hints, and so does a column whose gripper load,
// estimated from its recent requests (each a delivery and a return), is
// `hints.max_load` or more: there a fetch ahead that turns out wrong costs
// the queue more than the right ones save (docs/RESULTS.md, "Hints").
//
// Speculative work yields to real work. A real request for another disc of
// the column calls off a fetch whose disc has not left its shelf (the
// gripper's action in flight ends, nothing more is sent); once picked, the
// disc goes on to its player (the gripper's shortest way out: a place near
// the top instead of a carry back). A request for the fetched disc takes the
// fetch over from wherever it is. A disc no live hint names any more (a
// wrong hint) goes home when its column is idle; a fetch a fault broke is
// called off, and its disc goes home like any disc left behind.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/config.hpp"
#include "mhm/core/hint_book.hpp"
#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/timing.hpp"

namespace mhm::core {

class Prefetcher {
 public:
  // What the prefetcher needs of the manager's planning, as questions.
  struct Planning {
    std::function<bool(int column)> column_idle;         // nothing real waits for its gripper
    std::function<bool(int column)> deliveries_waiting;  // a real request waits for its gripper
    std::function<bool(DiscId d)> disc_free;             // no request or other work has the disc
    // Discs the book no longer holds go home: the manager's recovery gives
    // each the work that brings it home (eject, return; a stow from a gripper).
    std::function<void(TimeUs now)> send_home;
  };

  Prefetcher(const PlantConfig& cfg, Plan& plan, LowLevelPlanner& low_level, const AgentService& service,
             Planning planning);

  HintBook& book() { return book_; }
  const HintBook& book() const { return book_; }

  // After every change: yield to real requests, send wrong hints' discs
  // home, fetch what live hints want where the capacity allows.
  void step(TimeUs now);

  // A request for `d` (user at `post`, request `r`): if the disc is fetched
  // ahead, the delivery task that now carries the request (its player in
  // `player`); nullopt when the request is planned as usual. A fetch not yet
  // begun is taken back (the usual plan is as good).
  std::optional<TaskId> take_over(DiscId d, RequestId r, PostId post, int& player, TimeUs now);

  // A text for the hint's sender: what happens with it now.
  std::string outcome(DiscId d) const;
  // The column's gripper load estimated from its recent requests.
  double load(int column, TimeUs now) const;

 private:
  bool player_free(int p) const;
  int free_player(int column) const;  // -1: none beyond the reserve
  void yield(TimeUs now);
  void send_unwanted_home(TimeUs now);
  // A fetch whose task left the plan without putting its disc in its player
  // (a fault, an agent taken out) is called off.
  bool forget_broken();
  void fetch(TimeUs now);
  bool in_flight(const Prefetch& p) const { return plan_.task(p.task) != nullptr; }
  bool picked(const Prefetch& p) const;

  const PlantConfig& cfg_;
  Plan& plan_;
  LowLevelPlanner& low_level_;
  const AgentService& service_;
  Planning planning_;
  HintBook book_;
  double work_per_request_s_;   // a delivery and a return from mid-column, s
  std::vector<double> recent_;  // per column: requests, decayed with kLoadWindow
  std::vector<TimeUs> recent_at_;
};

}  // namespace mhm::core
