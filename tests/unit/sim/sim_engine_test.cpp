#include "mhm/sim/engine.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mhm::sim {
namespace {

TEST(EventSet, OrdersByTimeThenPriorityThenInsertion) {
  EventSet set;
  std::vector<std::string> order;
  set.push(20, EventPriority::User, [&] { order.push_back("t20"); });
  set.push(10, EventPriority::Wakeup, [&] { order.push_back("t10 wakeup"); });
  set.push(10, EventPriority::User, [&] { order.push_back("t10 user a"); });
  set.push(10, EventPriority::DeviceEnd, [&] { order.push_back("t10 device"); });
  set.push(10, EventPriority::User, [&] { order.push_back("t10 user b"); });
  while (!set.empty()) set.pop().action();
  EXPECT_EQ(order, (std::vector<std::string>{"t10 device", "t10 user a", "t10 user b", "t10 wakeup", "t20"}));
}

TEST(EventSet, CancelledEventsNeverRun) {
  EventSet set;
  int ran = 0;
  const EventId a = set.push(5, EventPriority::User, [&] { ran += 1; });
  set.push(6, EventPriority::User, [&] { ran += 10; });
  set.cancel(a);
  EXPECT_EQ(set.size(), 1u);
  EXPECT_EQ(set.next_time(), 6);
  while (!set.empty()) set.pop().action();
  EXPECT_EQ(ran, 10);
  EXPECT_EQ(set.next_time(), core::kNever);
}

TEST(Engine, AdvancesVirtualTimeAndLetsEventsSchedule) {
  Engine engine;
  AsFastAsPossible pacing;
  std::vector<TimeUs> seen;
  engine.at(100, EventPriority::User, [&] {
    seen.push_back(engine.now());
    engine.after(50, EventPriority::User, [&] { seen.push_back(engine.now()); });
  });
  engine.at(400, EventPriority::User, [&] { seen.push_back(engine.now()); });
  engine.run_until(300, pacing);
  EXPECT_EQ(seen, (std::vector<TimeUs>{100, 150}));
  EXPECT_EQ(engine.now(), 300);
  EXPECT_EQ(engine.pending(), 1u);
  engine.run_until(1000, pacing);
  EXPECT_EQ(seen.back(), 400);
  EXPECT_EQ(engine.events_processed(), 3u);
}

TEST(Engine, RefusesThePast) {
  Engine engine(1000);
  EXPECT_THROW(engine.at(999, EventPriority::User, [] {}), std::logic_error);
}

TEST(Engine, StopEndsTheRunAfterTheCurrentEvent) {
  Engine engine;
  AsFastAsPossible pacing;
  int ran = 0;
  engine.at(1, EventPriority::User, [&] {
    ++ran;
    engine.stop();
  });
  engine.at(2, EventPriority::User, [&] { ++ran; });
  engine.run_until(10, pacing);
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(engine.now(), 1);
}

TEST(Engine, SeveralEnginesAreIndependent) {
  Engine a, b;
  AsFastAsPossible pacing;
  int in_a = 0, in_b = 0;
  a.at(10, EventPriority::User, [&] { ++in_a; });
  b.at(20, EventPriority::User, [&] { ++in_b; });
  a.run_until(100, pacing);
  EXPECT_EQ(in_a, 1);
  EXPECT_EQ(in_b, 0);
  EXPECT_EQ(b.now(), 0);
}

class RecordingPacing : public Pacing {
 public:
  void wait_until(TimeUs t) override { asked.push_back(t); }
  std::vector<TimeUs> asked;
};

TEST(Engine, PacingIsAskedBeforeEachEvent) {
  Engine engine;
  RecordingPacing pacing;
  engine.at(7, EventPriority::User, [] {});
  engine.at(3, EventPriority::User, [] {});
  engine.run_until(10, pacing);
  EXPECT_EQ(pacing.asked, (std::vector<TimeUs>{3, 7}));
}

}  // namespace
}  // namespace mhm::sim

namespace mhm::sim {
namespace {

TEST(EventSet, CancellingAnEventThatRanChangesNothing) {
  EventSet set;
  int ran = 0;
  const EventId a = set.push(1, EventPriority::User, [&] { ++ran; });
  set.push(2, EventPriority::User, [&] { ++ran; });
  set.pop().action();
  set.cancel(a);
  set.cancel(a);
  EXPECT_EQ(set.size(), 1u);
  EXPECT_EQ(set.next_time(), 2);
  set.pop().action();
  EXPECT_EQ(ran, 2);
  EXPECT_TRUE(set.empty());
}

}  // namespace
}  // namespace mhm::sim
