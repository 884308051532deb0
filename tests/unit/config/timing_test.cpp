// The timing model against durations worked out by hand.
#include <gtest/gtest.h>

#include "mhm/core/timing.hpp"

namespace mhm::core {
namespace {

// Defaults: v 1.0 m/s, a 2.0 m/s^2, pitch 0.025 m, so v^2/a = 0.5 m = 20 levels.
// Carousel: 90 deg/s, 180 deg/s^2, so v^2/a = 45 deg.
const TimingModel kModel{PlantConfig{}};

TEST(TimingMove, LongMoveReachesTopSpeed) {
  // 100 levels = 2.5 m: 2.5/1 + 1/2 = 3.0 s
  EXPECT_EQ(kModel.move(0, 100), 3'000'000);
  // carousel level -1 to player level 102: 103 * 0.025 = 2.575 m -> 3.075 s
  EXPECT_EQ(kModel.move(-1, 102), 3'075'000);
}

TEST(TimingMove, ShortMoveIsTriangular) {
  // 10 levels = 0.25 m: 2 * sqrt(0.25 / 2) = 0.7071068 s
  EXPECT_EQ(kModel.move(10, 0), 707'107);
  // 1 level = 0.025 m: 2 * sqrt(0.0125) = 0.2236068 s
  EXPECT_EQ(kModel.move(41, 42), 223'607);
}

TEST(TimingMove, BothBranchesMeetAtTheBoundary) {
  // 20 levels = 0.5 m = v^2/a: 2 * sqrt(0.25) = 1.0 s = 0.5/1 + 1/2
  EXPECT_EQ(kModel.move(0, 20), 1'000'000);
  EXPECT_EQ(kModel.move(0, 21), from_seconds(0.525 + 0.5));
}

TEST(TimingMove, NoDistanceTakesNoTimeAndDirectionDoesNotMatter) {
  EXPECT_EQ(kModel.move(7, 7), 0);
  EXPECT_EQ(kModel.move(3, 90), kModel.move(90, 3));
}

TEST(TimingMove, UsesTheConfiguredAxis) {
  PlantConfig cfg;
  cfg.gripper.v_max_m_s = 0.5;
  cfg.gripper.a_max_m_s2 = 0.25;
  cfg.gripper.shelf_pitch_m = 0.1;
  const TimingModel model{cfg};
  // v^2/a = 1 m. 30 levels = 3 m: 3/0.5 + 0.5/0.25 = 8 s. 5 levels = 0.5 m: 2*sqrt(2) s.
  EXPECT_EQ(model.move(0, 30), 8'000'000);
  EXPECT_EQ(model.move(0, 5), 2'828'427);
}

TEST(TimingMove, AnAbsurdButValidAxisNeverEndsInsteadOfOverflowing) {
  PlantConfig cfg;
  cfg.gripper.shelf_pitch_m = 1e300;
  cfg.gripper.pick_s = 1e300;
  const TimingModel model{cfg};
  EXPECT_EQ(model.move(0, 100), kNever);
  EXPECT_EQ(model.pick(), kNever);
  EXPECT_EQ(model.move(0, 0), 0);
}

TEST(TimingRotate, LongTurnReachesTopSpeed) {
  // 90 deg: 90/90 + 90/180 = 1.5 s; 180 deg: 2 + 0.5 = 2.5 s
  EXPECT_EQ(kModel.rotate(0, 90), 1'500'000);
  EXPECT_EQ(kModel.rotate(0, 180), 2'500'000);
}

TEST(TimingRotate, GoesTheShortWayRound) {
  // 0 -> 270 is 90 deg backwards, not 270 forwards.
  EXPECT_EQ(kModel.rotate(0, 270), 1'500'000);
  // 350 -> 10 wraps through 0: 20 deg, triangular: 2 * sqrt(20/180) = 0.6666667 s
  EXPECT_EQ(kModel.rotate(350, 10), 666'667);
  EXPECT_EQ(kModel.rotate(10, 350), 666'667);
  EXPECT_EQ(kModel.rotate(-10, 370), 666'667);
  EXPECT_EQ(kModel.rotate(72, 72 + 360), 0);
}

TEST(TimingRotate, AngleDeltaIsSignedAndHalfOpen) {
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(350, 10), 20.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(10, 350), -20.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(0, 190), -170.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(0, 180), 180.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(180, 0), 180.0);  // -180 is outside (-180, 180]
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(0, -180), 180.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(0, 540), 180.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(720, 0), 0.0);
  EXPECT_DOUBLE_EQ(PlantGeometry::angle_delta(-30, 30), 60.0);
}

TEST(TimingFixed, DurationsComeFromTheConfigInMicroseconds) {
  PlantConfig cfg;
  cfg.gripper.pick_s = 1.25;
  cfg.gripper.place_s = 1.75;
  cfg.player.load_s = 2.5;
  cfg.player.eject_s = 3.0;
  cfg.matrix.connect_s = 0.2;
  const TimingModel model{cfg};
  EXPECT_EQ(model.pick(), 1'250'000);
  EXPECT_EQ(model.place(), 1'750'000);
  EXPECT_EQ(model.load(), 2'500'000);
  EXPECT_EQ(model.eject(), 3'000'000);
  EXPECT_EQ(model.connect(), 200'000);
  EXPECT_EQ(model.play(), 0);
}

}  // namespace
}  // namespace mhm::core
