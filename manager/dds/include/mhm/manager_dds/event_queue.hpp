#pragma once
// The hand-over from Fast DDS threads to the manager's own thread. Listener
// callbacks only push; the manager thread pops, so the core is only ever
// called from one thread and never from inside a DDS callback.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

namespace mhm::manager_dds {

template <class T>
class EventQueue {
 public:
  using Clock = std::chrono::steady_clock;

  void push(T item) {
    {
      std::lock_guard lock(mutex_);
      items_.push_back(std::move(item));
    }
    ready_.notify_one();
  }

  // Waits until an item is there or `deadline` passes; nullopt on timeout.
  std::optional<T> pop_until(Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    if (!ready_.wait_until(lock, deadline, [this] { return !items_.empty(); })) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  std::optional<T> try_pop() { return pop_until(Clock::time_point::min()); }

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
};

}  // namespace mhm::manager_dds
