#include "mhm/clients/wait_histogram.hpp"

#include <algorithm>

namespace mhm::clients {

std::size_t WaitHistogram::bucket_of(double wait_s) {
  if (wait_s < kLowestS) return 0;
  if (!(wait_s < kHighestS)) return kInside + 1;
  // Rounding at a bucket's edge may put a wait in its neighbour: the error
  // is then still below kRatio - 1 of the wait, and the clamp keeps extremes exact.
  const auto i = static_cast<std::size_t>(std::log(wait_s / kLowestS) / std::log(kRatio));
  return 1 + std::min(i, kInside - 1);
}

double WaitHistogram::middle_of(std::size_t bucket) {
  if (bucket == 0) return 0.5 * kLowestS;
  if (bucket > kInside) return kHighestS;  // clamped to the largest wait seen
  return kLowestS * std::pow(kRatio, static_cast<double>(bucket - 1) + 0.5);
}

void WaitHistogram::add(double wait_s) {
  wait_s = std::max(wait_s, 0.0);
  ++counts_[bucket_of(wait_s)];
  min_s_ = count_ == 0 ? wait_s : std::min(min_s_, wait_s);
  max_s_ = count_ == 0 ? wait_s : std::max(max_s_, wait_s);
  ++count_;
  sum_s_ += wait_s;
}

double WaitHistogram::mean_s() const { return count_ ? sum_s_ / static_cast<double>(count_) : 0.0; }

double WaitHistogram::percentile(double q) const {
  if (count_ == 0) return 0.0;
  const auto n = static_cast<double>(count_);
  const auto rank =
      std::clamp<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * n)), 1, count_);
  if (rank == 1) return min_s_;
  if (rank == count_) return max_s_;
  std::uint64_t below = 0;
  for (std::size_t b = 0; b < counts_.size(); ++b) {
    below += counts_[b];
    if (below >= rank) return std::clamp(middle_of(b), min_s_, max_s_);
  }
  return max_s_;  // not reached: the counts add up to count_
}

}  // namespace mhm::clients
