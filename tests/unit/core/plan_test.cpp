// The plan on its own: the predicted state follows every change of the net,
// and a task leaves with its last action.

#include <gtest/gtest.h>

#include "mhm/core/config.hpp"
#include "mhm/core/plan.hpp"

namespace mhm::core {
namespace {

struct PlanTest : ::testing::Test {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  PlantState current = PlantState::initial(cfg);
  Plan plan{current};
  const DiscId disc = 0;
  const Place shelf = current.where(disc);
  const AgentId gripper = linear_element(shelf.column);

  Action pick() const {
    Action a;
    a.kind = ActionKind::Pick;
    a.agent = gripper;
    a.place = shelf;
    a.level = shelf.index;
    a.disc = disc;
    return a;
  }
  Action move() const {
    Action a;
    a.kind = ActionKind::Move;
    a.agent = gripper;
    a.level = shelf.index;
    return a;
  }
};

TEST_F(PlanTest, PredictedStateHasATaskUntilItIsWithdrawn) {
  ASSERT_EQ(shelf.kind, PlaceKind::Shelf);
  const TaskId t = plan.open(Task{.kind = TaskKind::Stow, .disc = disc});
  const std::uint64_t before = plan.version();
  EXPECT_FALSE(plan.add(t, move(), {}, {gripper}).refused);
  EXPECT_FALSE(plan.add(t, pick(), {}, {gripper}).refused);
  EXPECT_GT(plan.version(), before);
  EXPECT_EQ(plan.predicted().where(disc), gripper_place(shelf.column));
  EXPECT_EQ(current.where(disc), shelf);  // the plant has not moved
  EXPECT_EQ(plan.task(t)->nodes_left, 2);

  const std::uint64_t added = plan.version();
  plan.withdraw(t);
  EXPECT_GT(plan.version(), added);
  EXPECT_EQ(plan.predicted(), current);
  EXPECT_TRUE(plan.net().empty());
  EXPECT_EQ(plan.task(t), nullptr);  // it left with its last action
}

TEST_F(PlanTest, WithdrawingKeepsWhatIsInFlight) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Stow, .disc = disc});
  const NodeId m = plan.add(t, move(), {}, {gripper}).id;
  plan.add(t, pick(), {}, {gripper});
  plan.mark_sent(m, 0, 10);
  EXPECT_TRUE(plan.task(t)->started);
  plan.withdraw(t);
  EXPECT_EQ(plan.net().size(), 1u);
  EXPECT_EQ(plan.predicted().gripper_level(shelf.column), shelf.index);  // the move still ends
  EXPECT_EQ(plan.predicted().where(disc), shelf);
}

TEST_F(PlanTest, ARefusedActionIsReported) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Stow});
  EXPECT_FALSE(plan.add(t, pick(), {}, {gripper}).refused);
  EXPECT_EQ(plan.add(t, pick(), {}, {gripper}).refused, "pick with a full gripper");
}

TEST_F(PlanTest, ADeliveryPlaysWhenItsPlayAndConnectHaveEnded) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Deliver, .request = 7, .disc = disc, .to_play = 2});
  Action play;
  play.kind = ActionKind::Play;
  play.agent = player(0);
  Action connect;
  connect.kind = ActionKind::Connect;
  connect.agent = switching_matrix();
  const NodeId p = plan.add(t, play, {}, {play.agent}).id;
  const NodeId c = plan.add(t, connect, {}, {}).id;
  plan.mark_sent(p, 0, 10);
  plan.mark_sent(c, 0, 10);
  EXPECT_FALSE(plan.complete(p).has_value());
  const auto playing = plan.complete(c);
  ASSERT_TRUE(playing.has_value());
  EXPECT_EQ(playing->request, 7u);
  EXPECT_EQ(plan.task(t), nullptr);
}

TEST_F(PlanTest, TakingBackLeavesNoTrace) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Stow, .disc = disc});
  plan.add(t, move(), {}, {gripper});
  plan.add(t, pick(), {}, {gripper});
  plan.take_back(t);
  EXPECT_TRUE(plan.net().empty());
  EXPECT_EQ(plan.task(t), nullptr);
  EXPECT_EQ(plan.predicted(), current);
}

}  // namespace
}  // namespace mhm::core
