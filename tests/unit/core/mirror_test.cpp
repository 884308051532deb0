// PlantState::mirror: an observer that hears only some peers (an agent in its
// DDS partitions) follows their reports without refusing on its own stale
// picture, and agrees with the full state on every part it hears about.

#include <gtest/gtest.h>

#include "mhm/core/config.hpp"
#include "mhm/core/plant_state.hpp"

namespace mhm::core {
namespace {

Action act(ActionKind kind, AgentId agent, DiscId disc = kNoDisc, Place place = {}) {
  Action a;
  a.kind = kind;
  a.agent = agent;
  a.disc = disc;
  a.place = place;
  return a;
}

TEST(Mirror, FollowsAHandOffItOnlyPartlyHeard) {
  const PlantConfig cfg;
  // Hears column 1's gripper and players, not column 0's: it never heard
  // column 0 take d off its shelf and hand it over through the carousel.
  PlantState partial = PlantState::initial(cfg);
  const DiscId d = partial.shelf(0, 0);
  ASSERT_NE(d, kNoDisc);
  const int p = cfg.players_per_column();  // column 1's first player
  EXPECT_NE(partial.apply(act(ActionKind::Place, linear_element(1), d, Place{PlaceKind::Player, 1, p})), std::nullopt)
      << "apply refuses: in this picture column 1's gripper holds nothing";
  partial.mirror(act(ActionKind::Place, linear_element(1), d, Place{PlaceKind::Player, 1, p}));
  EXPECT_EQ(partial.player_disc(p), d);
  EXPECT_EQ(partial.player_mode(p), PlayerMode::Tray);
  EXPECT_EQ(partial.shelf(0, 0), kNoDisc) << "d left the shelf the stale picture had it on";
  EXPECT_EQ(partial.where(d), (Place{PlaceKind::Player, 1, p}));

  partial.mirror(act(ActionKind::Load, player(p)));
  EXPECT_EQ(partial.player_mode(p), PlayerMode::Loaded);
  partial.mirror(act(ActionKind::Play, player(p)));
  EXPECT_EQ(partial.player_mode(p), PlayerMode::Playing);
  partial.mirror(act(ActionKind::Eject, player(p)));
  EXPECT_EQ(partial.player_mode(p), PlayerMode::Tray);
  partial.mirror(act(ActionKind::Pick, linear_element(1), d, Place{PlaceKind::Player, 1, p}));
  EXPECT_EQ(partial.player_mode(p), PlayerMode::Empty);
  EXPECT_EQ(partial.gripper(1), d);
}

TEST(Mirror, IgnoresWhatNoPlantCouldDo) {
  const PlantConfig cfg;
  PlantState s = PlantState::initial(cfg);
  const PlantState before = s;
  s.mirror(act(ActionKind::Pick, linear_element(99), 3, Place{PlaceKind::Shelf, 0, 0}));
  s.mirror(act(ActionKind::Place, linear_element(0), 12345, Place{PlaceKind::Shelf, 0, 0}));
  s.mirror(act(ActionKind::Place, linear_element(0), 3, Place{PlaceKind::Shelf, 0, 9999}));
  s.mirror(act(ActionKind::Load, player(-1)));
  EXPECT_EQ(s, before);
}

TEST(Mirror, APickEmptiesItsSourceAndAReportWithoutADiscUsesThePicture) {
  const PlantConfig cfg;
  PlantState s = PlantState::initial(cfg);
  const Place shelf{PlaceKind::Shelf, 0, 0};
  const DiscId stale = s.shelf(0, 0);
  const DiscId real = s.shelf(1, 0);  // the picture was wrong about shelf (0, 0)
  s.mirror(act(ActionKind::Pick, linear_element(0), real, shelf));
  EXPECT_EQ(s.gripper(0), real);
  EXPECT_EQ(s.shelf(0, 0), kNoDisc) << "the source is empty after a pick";
  EXPECT_EQ(s.where(stale).kind, PlaceKind::None) << "what the picture had there was not there";
  // A report that names no disc: the disc this picture has in the gripper.
  s.mirror(act(ActionKind::Place, linear_element(0), kNoDisc, shelf));
  EXPECT_EQ(s.shelf(0, 0), real);
  s.mirror(act(ActionKind::Pick, linear_element(0), kNoDisc, shelf));
  EXPECT_EQ(s.gripper(0), real);
}

}  // namespace
}  // namespace mhm::core
