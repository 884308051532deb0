#pragma once
// Discrete-event engine in virtual time, after OMNeT++ and ns-3: the event
// set, the engine and the pacing are separate classes. Events are ordered by
// (time, priority, insertion number), so ties run first-in first-out and a
// run repeats exactly. Time is an integer count of microseconds. No globals:
// any number of engines can live in one process.

#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::sim {

using core::TimeUs;
using EventId = std::uint64_t;

// Lower runs first among events at the same instant.
enum class EventPriority : std::int32_t {
  DeviceEnd = 0,  // an agent reports before anyone reacts to the same instant
  User = 10,      // arrivals, stops, give-ups
  Wakeup = 20,    // the manager's own timers, after everything else at that instant
};

struct Event {
  TimeUs time{0};
  EventPriority priority{EventPriority::User};
  EventId id{0};  // insertion number: the last tie-breaker
  std::function<void()> action;
};

// The pending events, earliest first. Cancellation is lazy: a cancelled event
// stays in the heap and is skipped when it reaches the top.
class EventSet {
 public:
  EventId push(TimeUs time, EventPriority priority, std::function<void()> action);
  void cancel(EventId id);
  bool empty();
  // The next live event's time; kNever when there is none.
  TimeUs next_time();
  // Removes and returns the next live event. Precondition: !empty().
  Event pop();
  std::size_t size() const { return heap_.size() - cancelled_count_; }

 private:
  struct Later {
    bool operator()(const Event& a, const Event& b) const;
  };
  void drop_cancelled_top();

  std::priority_queue<Event, std::vector<Event>, Later> heap_;
  // One bit per event ever pushed (ids are dense): set when it is cancelled
  // or has run. Cheaper than a hash set on the hot path, where every peek
  // checks the top.
  std::vector<bool> cancelled_{false};
  std::size_t cancelled_count_{0};
  EventId next_id_{1};
};

// How virtual time relates to the wall clock while the engine runs.
class Pacing {
 public:
  virtual ~Pacing() = default;
  // Called before the engine advances to `virtual_time`.
  virtual void wait_until(TimeUs virtual_time) = 0;
};

// Virtual time runs as fast as the events can be processed.
class AsFastAsPossible final : public Pacing {
 public:
  void wait_until(TimeUs /*virtual_time*/) override {}
};

class Engine {
 public:
  explicit Engine(TimeUs start = 0) : now_(start) {}

  TimeUs now() const { return now_; }
  // Schedules at an absolute time; a time in the past is misuse.
  EventId at(TimeUs time, EventPriority priority, std::function<void()> action);
  EventId after(TimeUs delay, EventPriority priority, std::function<void()> action) {
    return at(now_ + delay, priority, std::move(action));
  }
  void cancel(EventId id) { events_.cancel(id); }

  // Runs the next event; false when there is none.
  bool step(Pacing& pacing);
  // Runs every event up to and including `end`, then sets now() to `end`
  // (unless stopped earlier by stop()).
  void run_until(TimeUs end, Pacing& pacing);
  // Asks run_until to return after the current event.
  void stop() { stop_requested_ = true; }

  std::uint64_t events_processed() const { return processed_; }
  std::size_t pending() const { return events_.size(); }

 private:
  EventSet events_;
  TimeUs now_;
  std::uint64_t processed_{0};
  bool stop_requested_{false};
};

}  // namespace mhm::sim
