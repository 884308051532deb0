#pragma once
// The paper's "statistic processor": how often each disc is requested, with
// old requests fading exponentially (a half-life), so the housekeeper follows
// a change of taste (from Mahler to Sinatra) within a few half-lives.

#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::core {

class RequestStatistics {
 public:
  // Throws std::invalid_argument for discs < 0 or a half-life that is not > 0.
  RequestStatistics(int discs, double half_life_s);

  // One request for d at now. O(1) amortised. Throws std::out_of_range for an unknown disc.
  void record(DiscId d, TimeUs now);
  // Decayed request count of d at now: each past request counts 2^(-age / half_life).
  // 0 for an unknown disc (never requested).
  double weight(DiscId d, TimeUs now) const;
  std::vector<double> weights(TimeUs now) const;
  // weights(now), computed once per instant (the planner asks for every
  // return it weighs) and again after a record or a restore.
  const std::vector<double>& weights_at(TimeUs now);
  double total(TimeUs now) const;

  int discs() const { return static_cast<int>(raw_.size()); }
  double half_life_s() const { return half_life_s_; }

  // For the store: the weights as they were at reference_time().
  TimeUs reference_time() const { return reference_; }
  const std::vector<double>& raw() const { return raw_; }
  // Throws std::invalid_argument when raw has the wrong size or a negative or non-finite entry.
  void restore(std::vector<double> raw, TimeUs reference);

 private:
  // 2^((now - reference) / half_life): how much a request at now outweighs one at the reference.
  double growth(TimeUs now) const;
  void rebase(TimeUs now);

  double half_life_s_;
  TimeUs reference_{0};
  std::vector<double> raw_;  // weights at reference_
  double raw_total_{0.0};
  TimeUs cached_at_{-1};
  std::vector<double> cached_;
};

}  // namespace mhm::core
