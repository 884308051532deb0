#include "mhm/sim/engine.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace mhm::sim {

bool EventSet::Later::operator()(const Event& a, const Event& b) const {
  if (a.time != b.time) return a.time > b.time;
  if (a.priority != b.priority) return a.priority > b.priority;
  return a.id > b.id;
}

EventId EventSet::push(TimeUs time, EventPriority priority, std::function<void()> action) {
  const EventId id = next_id_++;
  cancelled_.push_back(false);
  heap_.push(Event{time, priority, id, std::move(action)});
  return id;
}

void EventSet::cancel(EventId id) {
  if (id == 0 || id >= next_id_ || cancelled_[id]) return;
  cancelled_[id] = true;
  ++cancelled_count_;
}

void EventSet::drop_cancelled_top() {
  while (cancelled_count_ > 0 && !heap_.empty() && cancelled_[heap_.top().id]) {
    --cancelled_count_;
    heap_.pop();
  }
}

bool EventSet::empty() {
  drop_cancelled_top();
  return heap_.empty();
}

TimeUs EventSet::next_time() {
  drop_cancelled_top();
  return heap_.empty() ? core::kNever : heap_.top().time;
}

Event EventSet::pop() {
  drop_cancelled_top();
  if (heap_.empty()) throw std::logic_error("EventSet::pop on an empty set");
  // priority_queue::top is const, but the element is popped right away and the
  // ordering never looks at `action`, so moving it out is safe and saves a copy.
  Event e = std::move(const_cast<Event&>(heap_.top()));
  heap_.pop();
  cancelled_[e.id] = true;  // gone: a late cancel() of it changes nothing
  return e;
}

EventId Engine::at(TimeUs time, EventPriority priority, std::function<void()> action) {
  if (time < now_) {
    throw std::logic_error("event scheduled in the past: " + std::to_string(time) + " < now " + std::to_string(now_));
  }
  return events_.push(time, priority, std::move(action));
}

bool Engine::step(Pacing& pacing) {
  if (events_.empty()) return false;
  Event e = events_.pop();
  pacing.wait_until(e.time);
  now_ = e.time;
  ++processed_;
  e.action();
  return true;
}

void Engine::run_until(TimeUs end, Pacing& pacing) {
  stop_requested_ = false;
  while (!stop_requested_ && events_.next_time() <= end) step(pacing);
  if (!stop_requested_ && now_ < end) now_ = end;
}

}  // namespace mhm::sim
