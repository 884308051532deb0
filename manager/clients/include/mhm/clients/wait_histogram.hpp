#pragma once
// The waits of a run in fixed memory, however long the run: mhm_loadgen may
// serve millions of users (a year at a high time scale) and used to keep
// every wait for its percentiles.
//
// kInside buckets grow geometrically by kRatio (2 %) from kLowestS (1 ms)
// to kHighestS (1e7 s, about 116 days), plus one below and one above; the
// count, sum, smallest and largest wait are kept exactly. A percentile is
// the nearest rank; its value is the geometric middle of the
// rank's bucket, clamped to the smallest and largest wait seen. So it is
// within kRelativeError (sqrt(1.02) - 1, under 1 %) of the exact nearest-rank
// wait for waits from 1 ms to 1e7 s, within 1 ms below 1 ms, and the largest
// wait seen above. The mean, the smallest (rank 1) and the largest (rank n)
// are exact.

#include <array>
#include <cmath>
#include <cstdint>

namespace mhm::clients {

class WaitHistogram {
 public:
  static constexpr double kRatio = 1.02;
  static constexpr double kLowestS = 1e-3;
  static constexpr std::size_t kInside = 1163;  // 1.02^1163 = 1.0e10
  static inline const double kHighestS = kLowestS * std::pow(kRatio, static_cast<double>(kInside));
  static inline const double kRelativeError = std::sqrt(kRatio) - 1.0;

  // A negative wait (none should be) counts as 0.
  void add(double wait_s);

  std::uint64_t count() const { return count_; }
  double mean_s() const;  // 0 when empty
  double min_s() const { return count_ ? min_s_ : 0.0; }
  double max_s() const { return count_ ? max_s_ : 0.0; }
  // q in [0, 1]: the wait with at least q of the waits at or below it; 0
  // when empty.
  double percentile(double q) const;

 private:
  static std::size_t bucket_of(double wait_s);
  static double middle_of(std::size_t bucket);

  // [0] below kLowestS, [1 .. kInside] inside, [kInside + 1] above kHighestS.
  std::array<std::uint64_t, kInside + 2> counts_{};  // 9.3 KB
  std::uint64_t count_{0};
  double sum_s_{0.0};
  double min_s_{0.0};
  double max_s_{0.0};
};

}  // namespace mhm::clients
