// The plant's geometry seen from above (label unit).
#include "mhm/dashboard/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mhm::dashboard {
namespace {

TEST(PlantGeometry, FiveColumnsStandSeventyTwoDegreesApart) {
  const core::PlantConfig cfg;  // 5 columns
  const PlantGeometry g(cfg);
  for (int c = 0; c < cfg.columns; ++c) {
    const auto d = g.direction(c);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    const double next = std::acos(std::clamp(d.dot(g.direction((c + 1) % cfg.columns)), -1.0, 1.0));
    EXPECT_NEAR(next * 180.0 / M_PI, 72.0, 1e-9) << "column " << c;
  }
}

TEST(PlantGeometry, LevelsGoOutwardsAPitchApartFromThePort) {
  const core::PlantConfig cfg;  // carousel level -1, shelves 0..99, players 100..102
  const PlantGeometry g(cfg);
  EXPECT_LT(g.port_position(2).norm(), g.level_position(2, cfg.column.carousel_level).norm());
  EXPECT_NEAR(g.radius_of_level(1) - g.radius_of_level(0), cfg.gripper.shelf_pitch_m, 1e-12);
  EXPECT_GT(g.player_position(0).norm(), g.level_position(0, cfg.column.shelves - 1).norm());
  // Player 4 is column 1's second player: along column 1's arm.
  EXPECT_NEAR(g.player_position(4).normalized().dot(g.direction(1)), 1.0, 1e-12);
  EXPECT_GT(g.extent(), g.player_position(14).norm());
}

TEST(PlantGeometry, SlotsTurnWithTheCarousel) {
  const core::PlantConfig cfg;  // 10 slots, 36 degrees apart
  const PlantGeometry g(cfg);
  EXPECT_TRUE(g.slot_position(0, 36.0).isApprox(g.slot_position(1, 0.0), 1e-12));
  EXPECT_EQ(g.slot_at_port(0, 0.0), 0);
  EXPECT_EQ(g.slot_at_port(1, 0.0), 2);  // column 1 at 72 degrees
  EXPECT_EQ(g.slot_at_port(0, 36.0), 9);
  EXPECT_EQ(g.slot_at_port(0, 18.0), -1);  // between two slots
}

}  // namespace
}  // namespace mhm::dashboard
