// The low-level planner on its own: a route becomes elementary actions in
// the plan, with the arcs of the carousel hand-off.

#include <gtest/gtest.h>

#include <algorithm>

#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/manager.hpp"

namespace mhm::core {
namespace {

struct Notes : ManagerOutputs {
  void send(const Action&) override {}
  void publish(const RequestStatus&) override {}
  void note(TimeUs, const std::string& text) override { texts.push_back(text); }
  std::vector<std::string> texts;
};

struct LowLevelPlannerTest : ::testing::Test {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  TimingModel timing{cfg};
  PlantState current = PlantState::initial(cfg);
  Plan plan{current};
  Notes notes;
  LowLevelPlanner planner{cfg, timing, plan, notes};

  std::vector<const NetNode*> nodes() const {
    std::vector<const NetNode*> out;
    for (const auto& [id, n] : plan.net().nodes()) out.push_back(&n);
    return out;
  }
};

TEST_F(LowLevelPlannerTest, ACarouselTransferHandsTheDiscOverAtThePorts) {
  const DiscId disc = 0;
  const Place shelf = current.where(disc);
  ASSERT_EQ(shelf.kind, PlaceKind::Shelf);
  const int a = shelf.column;
  const int b = (a + 1) % cfg.columns;
  const int p = b * cfg.players_per_column();  // the first player of column b
  const PostId post = 3;
  const TaskId t = plan.open(Task{.kind = TaskKind::Deliver, .request = 1, .disc = disc, .post = post});
  const Route route{.source = shelf, .column = a, .to_column = b, .player = p, .slot = 0};
  planner.expand(t, route, disc, 0);

  const auto n = nodes();
  using K = ActionKind;
  const std::vector<std::pair<K, AgentId>> expected{
      {K::Move, linear_element(a)},    {K::Pick, linear_element(a)},  {K::Rotate, carousel()},
      {K::Move, linear_element(a)},    {K::Place, linear_element(a)}, {K::Rotate, carousel()},
      {K::Move, linear_element(b)},    {K::Pick, linear_element(b)},  {K::Move, linear_element(b)},
      {K::Place, linear_element(b)},   {K::Load, player(p)},          {K::Play, player(p)},
      {K::Connect, switching_matrix()}};
  ASSERT_EQ(n.size(), expected.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    EXPECT_EQ(n[i]->action.kind, expected[i].first) << i;
    EXPECT_EQ(n[i]->action.agent, expected[i].second) << i;
  }
  // Gripper a places into the slot only once the carousel has turned it to
  // a's port; gripper b picks only once it has turned on to b's.
  auto has_parent = [&](std::size_t child, std::size_t parent) {
    const auto& ps = n[child]->parents;
    return std::find(ps.begin(), ps.end(), n[parent]->action.id) != ps.end();
  };
  EXPECT_TRUE(has_parent(4, 2));
  EXPECT_TRUE(has_parent(7, 5));
  EXPECT_DOUBLE_EQ(n[2]->action.angle_deg, timing.geometry().port_angle_deg(0, a));
  EXPECT_DOUBLE_EQ(n[5]->action.angle_deg, timing.geometry().port_angle_deg(0, b));
  EXPECT_EQ(n[12]->action.post, post);

  EXPECT_TRUE(notes.texts.empty());  // the predicted state took every action
  EXPECT_EQ(plan.predicted().where(disc), player_place(b, p));
  EXPECT_EQ(plan.predicted().player_mode(p), PlayerMode::Playing);
  EXPECT_EQ(plan.predicted().post_player(post), p);
  EXPECT_EQ(plan.task(t)->to_play, 2);
  EXPECT_EQ(plan.task(t)->connect, n[12]->action.id);
}

TEST_F(LowLevelPlannerTest, SwitchingKeepsTheOrderOfAPost) {
  const TaskId t = plan.open(Task{.kind = TaskKind::Stop});
  const NodeId connect = planner.switching(t, ActionKind::Connect, 0, 1, {}, 0);
  EXPECT_TRUE(planner.switching_pending(0));
  EXPECT_FALSE(planner.switching_pending(1));
  const NodeId disconnect = planner.switching(t, ActionKind::Disconnect, 0, 1, {}, 0);
  EXPECT_EQ(plan.net().find(disconnect)->parents, (std::vector<NodeId>{connect}));
}

}  // namespace
}  // namespace mhm::core
