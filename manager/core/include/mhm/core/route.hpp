#pragma once
// A route: where a macro action takes its disc and how, decided from the
// predicted state (the paper's step (i): select player and shelf). The route
// estimator proposes it and times it; the low-level planner expands it into
// elementary actions.

#include "mhm/core/config.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

struct Route {
  Place source;       // shelf, gripper, carousel slot or player
  int column{-1};     // the gripper that acquires the disc
  int to_column{-1};  // the gripper that delivers it (== column unless via carousel)
  int player{-1};     // destination player, or -1 for a shelf
  int shelf{-1};      // destination shelf level in to_column
  int slot{-1};       // carousel slot used for a transfer
  double estimate_s{0};
};

}  // namespace mhm::core
