// The plant's geometry: the timing model's distances and angles, and the
// plant seen from above as the dashboard draws it.
#include "mhm/core/plant_geometry.hpp"
#include "mhm/core/timing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mhm::core {
namespace {

TEST(PlantGeometry, FiveColumnsStandSeventyTwoDegreesApart) {
  const PlantConfig cfg;  // 5 columns
  const PlantGeometry g(cfg);
  for (int c = 0; c < cfg.columns; ++c) {
    const auto d = g.direction(c);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const double next = std::acos(std::clamp(d.dot(g.direction((c + 1) % cfg.columns)), -1.0, 1.0));
    EXPECT_NEAR(next * 180.0 / M_PI, 72.0, 1e-9) << "column " << c;
  }
}

TEST(PlantGeometry, LevelsGoOutwardsAPitchApartFromThePort) {
  const PlantConfig cfg;  // carousel level -1, shelves 0..99, players 100..102
  const PlantGeometry g(cfg);
  EXPECT_LT(g.port_position(2).norm(), g.level_position(2, cfg.column.carousel_level).norm());
  EXPECT_NEAR(g.radius_of_level(1) - g.radius_of_level(0), cfg.gripper.shelf_pitch_m, 1e-12);
  EXPECT_GT(g.player_position(0).norm(), g.level_position(0, cfg.column.shelves - 1).norm());
  // Player 4 is column 1's second player: along column 1's arm.
  EXPECT_NEAR(g.player_position(4).normalized().dot(g.direction(1)), 1.0, 1e-12);
  EXPECT_GT(g.extent(), g.player_position(14).norm());
}

TEST(PlantGeometry, SlotsTurnWithTheCarousel) {
  const PlantConfig cfg;  // 10 slots, 36 degrees apart
  const PlantGeometry g(cfg);
  EXPECT_TRUE(g.slot_position(0, 36.0).isApprox(g.slot_position(1, 0.0), 1e-12));
  EXPECT_EQ(g.slot_at_port(0, 0.0), 0);
  EXPECT_EQ(g.slot_at_port(1, 0.0), 2);  // column 1 at 72 degrees
  EXPECT_EQ(g.slot_at_port(0, 36.0), 9);
  EXPECT_EQ(g.slot_at_port(0, 18.0), -1);  // between two slots
}

// The timing model's distances and angles are the geometry's, and the slot
// the planner turns to a port is the one the dashboard draws there.
TEST(PlantGeometry, TravelsAndTurnsAreTheTimingModels) {
  const PlantConfig cfg;
  const PlantGeometry g(cfg);
  const TimingModel timing(cfg);
  EXPECT_DOUBLE_EQ(g.travel_m(10, 30), 20 * cfg.gripper.shelf_pitch_m);
  EXPECT_DOUBLE_EQ(g.travel_m(30, 10), g.travel_m(10, 30));
  EXPECT_EQ(timing.move(10, 30), timing.move(30, 10));
  EXPECT_GT(timing.move(10, 30), timing.move(10, 20));
  EXPECT_DOUBLE_EQ(g.port_angle_deg(0, 1), g.column_angle_deg(1));
  for (int slot = 0; slot < cfg.carousel.slots; ++slot)
    for (int c = 0; c < cfg.columns; ++c) {
      const double a = g.port_angle_deg(slot, c);
      EXPECT_GE(a, 0.0);
      EXPECT_LT(a, 360.0);
      EXPECT_EQ(g.slot_at_port(c, a), slot) << "slot " << slot << " column " << c;
    }
  EXPECT_EQ(timing.rotate(0, g.port_angle_deg(0, 1)), timing.rotate(g.port_angle_deg(0, 1), 0));
}

}  // namespace
}  // namespace mhm::core
