// The executor on its own: what it sends, the reports it accepts, and the
// deadline of a report that never comes.

#include <gtest/gtest.h>

#include "mhm/core/executor.hpp"
#include "mhm/core/manager.hpp"

namespace mhm::core {
namespace {

struct Sent : ManagerOutputs {
  void send(const Action& a) override { actions.push_back(a); }
  void publish(const RequestStatus&) override {}
  std::vector<Action> actions;
};

ActionReport report(NodeId id, AgentId agent) {
  ActionReport r;
  r.id = id;
  r.agent = agent;
  return r;
}

struct ExecutorTest : ::testing::Test {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  TimingModel timing{cfg};
  PlantState current = PlantState::initial(cfg);
  Plan plan{current};
  AgentService service;
  Sent out;
  Executor executor{cfg, timing, plan, service, out};
  std::vector<Task> started;

  void dispatch(TimeUs now) {
    executor.dispatch(now, [&](const Task& t) { started.push_back(t); });
  }
  NodeId add(TaskId t, ActionKind k, AgentId agent, std::vector<NodeId> after = {}) {
    Action a;
    a.kind = k;
    a.agent = agent;
    a.estimate = from_seconds(2.0);
    return plan.add(t, a, after, {agent}).id;
  }
};

TEST_F(ExecutorTest, AMissingReportIsOverdueAtItsDeadline) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Park});
  const NodeId rotate = add(t, ActionKind::Rotate, carousel());
  dispatch(0);
  ASSERT_EQ(out.actions.size(), 1u);
  EXPECT_TRUE(executor.busy(carousel()));
  const NetNode* n = plan.net().find(rotate);
  // The rotation's estimate is made again from the current angle (0: no motion).
  const TimeUs deadline =
      from_seconds(cfg.planner.timeout_factor * to_seconds(n->action.estimate) + cfg.planner.timeout_margin_s);
  EXPECT_EQ(executor.next_deadline(), deadline);
  EXPECT_TRUE(executor.overdue(deadline - 1).empty());
  const auto late = executor.overdue(deadline);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].action.id, rotate);
  executor.release(carousel());
  EXPECT_FALSE(executor.busy(carousel()));
}

TEST_F(ExecutorTest, AReportMustComeFromTheAgentItWasSentTo) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Park});
  const NodeId move = add(t, ActionKind::Move, linear_element(1));
  const NodeId other = add(t, ActionKind::Move, linear_element(2));
  (void)other;
  EXPECT_TRUE(std::holds_alternative<std::string>(executor.accept(report(move, linear_element(1)))));
  dispatch(0);
  const auto wrong = executor.accept(report(move, linear_element(3)));
  ASSERT_TRUE(std::holds_alternative<std::string>(wrong));
  EXPECT_NE(std::get<std::string>(wrong).find("it was sent to linear_element/1"), std::string::npos);
  const auto right = executor.accept(report(move, linear_element(1)));
  ASSERT_TRUE(std::holds_alternative<NetNode>(right));
  EXPECT_EQ(std::get<NetNode>(right).action.id, move);
  EXPECT_FALSE(executor.busy(linear_element(1)));
}

TEST_F(ExecutorTest, AnAgentOutOfServiceOrBusyGetsNothing) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Park});
  add(t, ActionKind::Move, linear_element(0));
  add(t, ActionKind::Move, linear_element(0));
  add(t, ActionKind::Eject, player(2));
  service.take_out(player(2), OutOfService::Operator, "taken out for maintenance");
  dispatch(0);
  ASSERT_EQ(out.actions.size(), 1u);  // the second move waits for the first
  EXPECT_EQ(out.actions[0].agent, linear_element(0));
  EXPECT_EQ(started.size(), 1u);
  EXPECT_TRUE(plan.task(t)->started);
}

TEST_F(ExecutorTest, AnActionNamesTheActionsOfOtherAgentsItWaitedFor) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Park});
  const NodeId rotate = add(t, ActionKind::Rotate, carousel());
  const NodeId move = add(t, ActionKind::Move, linear_element(0));
  const NodeId pick = add(t, ActionKind::Pick, linear_element(0), {rotate});
  dispatch(0);
  ASSERT_EQ(out.actions.size(), 2u);
  EXPECT_TRUE(out.actions[0].causes.empty());
  for (NodeId id : {rotate, move}) {
    ASSERT_TRUE(std::holds_alternative<NetNode>(executor.accept(report(id, plan.net().find(id)->action.agent))));
    plan.complete(id);
  }
  dispatch(1);
  ASSERT_EQ(out.actions.size(), 3u);
  EXPECT_EQ(out.actions[2].id, pick);
  EXPECT_EQ(out.actions[2].causes, (std::vector<ActionId>{rotate}));  // not its own agent's move
}

}  // namespace
}  // namespace mhm::core
