#include "mhm/sim/clientele.hpp"

#include <cmath>
#include <string>

namespace mhm::sim {

Clientele::Clientele(const Workload& w, double default_priority)
    : population_(w.population), default_priority_(default_priority) {}

Clientele::Person Clientele::who(const Arrival& a) {
  if (a.over_requesting) return {a.user};
  if (a.priority == default_priority_) return {member(a)};
  const std::string cls = "regular" + std::to_string(static_cast<int>(std::lround(a.priority * 100))) + "-";
  for (int k = 0;; ++k) {
    UserId u = cls + std::to_string(k);
    if (here_.count(u)) continue;
    const bool first = known_regulars_.insert(u).second;
    return {u, first};
  }
}

// The arrival's new name "uK" picks where to start looking, so members come
// in no fixed order and the same trace gives the same people.
UserId Clientele::member(const Arrival& a) const {
  if (!population_) return a.user;
  const auto n = static_cast<std::uint64_t>(*population_);
  const std::uint64_t start = std::stoull(a.user.substr(1)) % n;
  for (std::uint64_t k = 0; k < n; ++k) {
    UserId u = "u" + std::to_string((start + k) % n);
    if (!here_.count(u)) return u;
  }
  return a.user;  // everyone is here already: a stranger
}

}  // namespace mhm::sim
