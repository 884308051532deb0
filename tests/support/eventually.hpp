#pragma once
// Waiting for a condition in a test of real processes: true as soon as it
// holds, false if it still does not after `within` (checked once more at the
// end). The bound is how long a test gives up after, never a measurement.

#include <chrono>
#include <thread>

namespace mhm::testing {

template <class Pred>
bool eventually(Pred&& holds, std::chrono::steady_clock::duration within,
                std::chrono::steady_clock::duration every = std::chrono::milliseconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < deadline) {
    if (holds()) return true;
    std::this_thread::sleep_for(every);
  }
  return holds();
}

}  // namespace mhm::testing
