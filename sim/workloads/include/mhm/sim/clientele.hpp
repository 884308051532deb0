#pragma once
// Who an arrival is: the people of a workload's clientele, shared by mhm_sim
// and mhm_loadgen so that both put the same people in front of the manager
// (and its user registry stays the size of the clientele, not of the run).
//  - an over-requesting arrival is its own "greedyK", here or not;
//  - an arrival whose priority is not the plant's default is one of a few
//    regulars of that class ("regular50-0", ...), someone whose factor an
//    operator set once (staff, researchers);
//  - anyone else is a member of the population (u0 .. uN-1) who is not
//    already here, or, with no population, the arrival's own new name.
// A person is here from came() to left(); meanwhile no other arrival gets
// their name.

#include <cstdint>
#include <optional>
#include <set>

#include "mhm/sim/workload.hpp"

namespace mhm::sim {

class Clientele {
 public:
  Clientele(const Workload& w, double default_priority);

  struct Person {
    UserId user;
    // A regular's first visit: the caller sets their priority factor
    // (the arrival's) before their first request.
    bool set_priority{false};
  };
  Person who(const Arrival& a);

  void came(const UserId& user) { here_.insert(user); }
  void left(const UserId& user) { here_.erase(user); }
  std::size_t here() const { return here_.size(); }

 private:
  UserId member(const Arrival& a) const;

  std::optional<int> population_;
  double default_priority_;
  std::set<UserId> here_;
  std::set<UserId> known_regulars_;
};

}  // namespace mhm::sim
