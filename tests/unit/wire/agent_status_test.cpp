// An agent's truth through mhm/agent_status and back: each kind carries the
// part it owns, adopt_status writes exactly that part, and malformed statuses
// are refused without changing anything.
#include <gtest/gtest.h>

#include "mhm/wire/agent_status.hpp"

namespace mhm::wire {
namespace {

core::PlantConfig plant() { return core::PlantConfig{}; }

TEST(AgentStatus, LinearElementCarriesItsColumnAndGripper) {
  const auto cfg = plant();
  core::PlantState truth = core::PlantState::initial(cfg);
  truth.put(15, core::gripper_place(0));  // picked from level 3 of column 0
  truth.set_gripper_level(0, 3);
  const AgentStatus s =
      status_of(core::linear_element(0), truth, AgentActivity{AgentState::Busy, 9, 4, 1, {}, {}, {}, {}});
  EXPECT_EQ(s.holding(), 15);
  EXPECT_EQ(s.level(), 3);
  ASSERT_EQ(s.contents().size(), 100u);
  EXPECT_EQ(s.contents()[3], -1);
  EXPECT_EQ(s.contents()[4], 20);
  EXPECT_EQ(s.state(), static_cast<uint8_t>(AgentState::Busy));
  EXPECT_EQ(s.current_action(), 9u);

  core::PlantState mirror = core::PlantState::initial(cfg);  // knows nothing of the pick
  ASSERT_FALSE(adopt_status(s, cfg, mirror));
  EXPECT_EQ(mirror.gripper(0), 15);
  EXPECT_EQ(mirror.shelf(0, 3), core::kNoDisc);
  EXPECT_EQ(mirror.where(15), core::gripper_place(0));
  EXPECT_EQ(mirror.gripper_level(0), 3);
  EXPECT_EQ(mirror, truth);
}

TEST(AgentStatus, CarouselAndPlayerCarryTheirContents) {
  const auto cfg = plant();
  core::PlantState truth = core::PlantState::initial(cfg);
  truth.put(7, core::slot_place(4));
  truth.set_carousel_angle(144.0);
  truth.put(8, core::player_place(cfg.column_of_player(5), 5));
  truth.set_player_mode(5, core::PlayerMode::Playing);

  core::PlantState mirror = core::PlantState::initial(cfg);
  ASSERT_FALSE(adopt_status(status_of(core::carousel(), truth, {}), cfg, mirror));
  ASSERT_FALSE(adopt_status(status_of(core::player(5), truth, {}), cfg, mirror));
  EXPECT_EQ(mirror.slot(4), 7);
  EXPECT_DOUBLE_EQ(mirror.carousel_angle(), 144.0);
  EXPECT_EQ(mirror.player_disc(5), 8);
  EXPECT_EQ(mirror.player_mode(5), core::PlayerMode::Playing);
  EXPECT_EQ(mirror.where(8).kind, core::PlaceKind::Player);
}

TEST(AgentStatus, MalformedStatusChangesNothing) {
  const auto cfg = plant();
  const core::PlantState before = core::PlantState::initial(cfg);
  core::PlantState mirror = before;
  AgentStatus s = status_of(core::linear_element(1), before, {});
  s.contents()[0] = 5000;  // no such disc
  EXPECT_TRUE(adopt_status(s, cfg, mirror));
  s = status_of(core::linear_element(1), before, {});
  s.contents().pop_back();  // a shelf missing
  EXPECT_TRUE(adopt_status(s, cfg, mirror));
  s = status_of(core::player(2), before, {});
  s.contents()[1] = 9;  // no such mode
  EXPECT_TRUE(adopt_status(s, cfg, mirror));
  s.kind(7);  // no such agent kind
  EXPECT_TRUE(adopt_status(s, cfg, mirror));
  EXPECT_EQ(mirror, before);
}

}  // namespace
}  // namespace mhm::wire
