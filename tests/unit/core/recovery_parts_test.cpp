// The parts around a fault and idle time, each on its own: homing brings a
// disc left behind home, the fault response replans or fails a request, and
// the housekeeping schedule waits for a column's idle delay.

#include <gtest/gtest.h>

#include "core_parts.hpp"

namespace mhm::core {
namespace {

struct PartsTest : ::testing::Test, mhm::testing::CoreParts {
  const Place shelf = current.where(5);

  // Plays disc 5, commits its delivery and sends its first action.
  NetNode deliver_and_send() {
    book.play(PlayRequest{"ann", 0, 5}, 0);
    commit(5);
    executor.dispatch(0, [&](const Task& task) { book.executing(task, 0); });
    return executor.in_flight_on(linear_element(shelf.column)).at(0);
  }
};

TEST_F(PartsTest, HomingStowsADiscLeftInAGripper) {
  current.put(5, gripper_place(shelf.column));
  plan.rebase();
  homing.recover(book, 0);
  ASSERT_EQ(planner.pending(shelf.column).size(), 1u);
  EXPECT_EQ(planner.pending(shelf.column)[0].kind, MacroKind::Stow);
  EXPECT_TRUE(homing.has_work(5, book));
  homing.recover(book, 0);  // once
  EXPECT_EQ(planner.pending(shelf.column).size(), 1u);
}

TEST_F(PartsTest, HomingStopsAPlayingDiscWithDisconnectEjectAndReturn) {
  homing.stop_playing(5, 0, 0, 0);
  EXPECT_EQ(plan.net().size(), 2u);
  ASSERT_EQ(planner.size(), 1u);
  EXPECT_EQ(planner.pending(cfg.column_of_player(0))[0].kind, MacroKind::Return);
}

TEST_F(PartsTest, AFailedActionPlansItsRequestAgain) {
  const NetNode n = deliver_and_send();
  ASSERT_TRUE(std::holds_alternative<NetNode>(
      executor.accept(ActionReport{.id = n.action.id, .agent = n.action.agent, .ok = false, .reason = "jammed"})));
  response.fault(n, "jammed", false, 0);
  EXPECT_EQ(out.statuses.back().state, RequestState::Queued);
  EXPECT_NE(out.statuses.back().reason.find("jammed"), std::string::npos);
  EXPECT_TRUE(service.in_service(n.action.agent));  // one failure is not three
}

TEST_F(PartsTest, AMissingReportTakesTheAgentOutOfServiceAndPlansTheRequestAgain) {
  const NetNode n = deliver_and_send();  // the gripper's move to the shelf: no disc in hand
  response.time_out(executor.next_deadline());
  // Its report may be lost: the agent's next status says how it stands.
  EXPECT_TRUE(service.in_service(n.action.agent));
  EXPECT_TRUE(response.awaits_word(n.action.agent));
  // Still at it past its deadline: it hangs.
  EXPECT_FALSE(response.heard_from(n.action.agent,
                                   AgentReturn{.current = n.action.id, .last = std::nullopt, .restarted = false}, 0));
  EXPECT_FALSE(service.in_service(n.action.agent));
  EXPECT_FALSE(faults.uncertain(5));
  EXPECT_EQ(out.statuses.back().state, RequestState::Queued);
  EXPECT_EQ(out.statuses.back().reason, "waiting: " + to_string(n.action.agent) + " is out of service");
  response.bring_in(n.action.agent, OutOfService::Faulted, 0);
  EXPECT_TRUE(service.in_service(n.action.agent));
}

TEST_F(PartsTest, TheScheduleWaitsForTheIdleDelay) {
  schedule.run(0, [](DiscId) { return false; });
  EXPECT_EQ(plan.net().size(), 0u);
  const TimeUs due = schedule.due();
  EXPECT_EQ(due, from_seconds(cfg.housekeeper.idle_delay_s));
  schedule.run(due, [](DiscId) { return false; });
  EXPECT_GT(plan.net().size(), 0u);  // a park or a relocation
}

}  // namespace
}  // namespace mhm::core
