#pragma once
// The manager's own dispatch latency: from the arrival of a
// sample in a DDS callback to the write of the first command it caused.
// Kept over a window of the latest samples so that a status or a snapshot
// shows how the manager does now, not averaged over a week of uptime.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mhm::manager_dds {

class LatencyWindow {
 public:
  explicit LatencyWindow(std::size_t capacity = 1024);

  void add(std::int64_t us);
  // The q-quantile (0..1) of the window, nearest rank; -1 when empty.
  std::int64_t percentile(double q) const;
  std::uint64_t samples() const { return total_; }  // ever added

 private:
  std::vector<std::int64_t> ring_;
  std::size_t capacity_;
  std::size_t next_{0};
  std::uint64_t total_{0};
};

}  // namespace mhm::manager_dds
