#include "mhm/manager_dds/latency.hpp"

#include <algorithm>
#include <cmath>

namespace mhm::manager_dds {

LatencyWindow::LatencyWindow(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {
  ring_.reserve(capacity_);
}

void LatencyWindow::add(std::int64_t us) {
  if (ring_.size() < capacity_)
    ring_.push_back(us);
  else
    ring_[next_] = us;
  next_ = (next_ + 1) % capacity_;
  ++total_;
}

std::int64_t LatencyWindow::percentile(double q) const {
  if (ring_.empty()) return -1;
  std::vector<std::int64_t> sorted = ring_;
  // Nearest rank: the smallest sample with at least q of the window at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size())));
  const std::size_t i = rank == 0 ? 0 : rank - 1;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(i), sorted.end());
  return sorted[i];
}

}  // namespace mhm::manager_dds
