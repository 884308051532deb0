// The shipped plant files load, and what loads is what the structs say.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "mhm/core/config.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/timing.hpp"

namespace mhm::core {
namespace {

const std::string kLaunchDir = MHM_LAUNCH_DIR;

PlantConfig load_ok(const std::string& path) {
  auto result = load_plant_config(path);
  if (const auto* error = std::get_if<ConfigError>(&result)) {
    ADD_FAILURE() << error->message();
    return {};
  }
  return std::get<PlantConfig>(result);
}

TEST(PlantConfigLoad, ShippedPlantIsTheDesignDefaults) {
  const PlantConfig cfg = load_ok(kLaunchDir + "/plant.yaml");
  const PlantConfig defaults;
  EXPECT_EQ(cfg.source, kLaunchDir + "/plant.yaml");
  EXPECT_EQ(cfg.columns, 5);
  EXPECT_EQ(cfg.column.shelves, 100);
  EXPECT_EQ(cfg.column.player_levels, (std::vector<int>{100, 101, 102}));
  EXPECT_EQ(cfg.column.carousel_level, -1);
  EXPECT_DOUBLE_EQ(cfg.gripper.v_max_m_s, 1.0);
  EXPECT_DOUBLE_EQ(cfg.gripper.a_max_m_s2, 2.0);
  EXPECT_DOUBLE_EQ(cfg.gripper.shelf_pitch_m, 0.025);
  EXPECT_DOUBLE_EQ(cfg.gripper.pick_s, 1.5);
  EXPECT_DOUBLE_EQ(cfg.gripper.place_s, 1.5);
  EXPECT_EQ(cfg.carousel.slots, 10);
  EXPECT_DOUBLE_EQ(cfg.carousel.v_max_deg_s, 90.0);
  EXPECT_DOUBLE_EQ(cfg.carousel.a_max_deg_s2, 180.0);
  EXPECT_DOUBLE_EQ(cfg.player.load_s, 2.0);
  EXPECT_DOUBLE_EQ(cfg.player.eject_s, 2.0);
  EXPECT_DOUBLE_EQ(cfg.matrix.connect_s, 0.2);
  EXPECT_EQ(cfg.posts, 30);
  EXPECT_EQ(cfg.discs, 480);
  // The optional sections are spelled out in the file with the struct defaults.
  EXPECT_EQ(cfg.planner.policy, defaults.planner.policy);
  EXPECT_DOUBLE_EQ(cfg.planner.timeout_factor, defaults.planner.timeout_factor);
  EXPECT_DOUBLE_EQ(cfg.planner.timeout_margin_s, defaults.planner.timeout_margin_s);
  EXPECT_DOUBLE_EQ(cfg.users.default_priority, defaults.users.default_priority);
  EXPECT_EQ(cfg.users.max_active_requests, defaults.users.max_active_requests);
  EXPECT_EQ(cfg.users.max_requests_per_window, defaults.users.max_requests_per_window);
  EXPECT_DOUBLE_EQ(cfg.users.window_s, defaults.users.window_s);
  EXPECT_DOUBLE_EQ(cfg.users.disqualify_s, defaults.users.disqualify_s);
  EXPECT_EQ(cfg.housekeeper.enabled, defaults.housekeeper.enabled);
  EXPECT_DOUBLE_EQ(cfg.housekeeper.half_life_h, defaults.housekeeper.half_life_h);
  EXPECT_DOUBLE_EQ(cfg.housekeeper.idle_delay_s, defaults.housekeeper.idle_delay_s);
  EXPECT_DOUBLE_EQ(cfg.housekeeper.hysteresis, defaults.housekeeper.hysteresis);
  EXPECT_EQ(cfg.hints.enabled, defaults.hints.enabled);
  EXPECT_DOUBLE_EQ(cfg.hints.horizon_s, defaults.hints.horizon_s);
  EXPECT_EQ(cfg.hints.max_per_user_per_min, defaults.hints.max_per_user_per_min);
  EXPECT_EQ(cfg.hints.reserve_players, defaults.hints.reserve_players);
  EXPECT_DOUBLE_EQ(cfg.hints.max_load, defaults.hints.max_load);
  EXPECT_EQ(cfg.players(), 15);
  EXPECT_EQ(cfg.shelves(), 500);
  EXPECT_DOUBLE_EQ(cfg.column_angle_deg(1), 72.0);
}

TEST(PlantConfigLoad, EightColumnsOfTwoHundredShelvesLoad) {
  const PlantConfig cfg = load_ok(kLaunchDir + "/plant-8x200.yaml");
  EXPECT_EQ(cfg.columns, 8);
  EXPECT_EQ(cfg.column.shelves, 200);
  EXPECT_EQ(cfg.players_per_column(), 2);
  EXPECT_EQ(cfg.players(), 16);
  EXPECT_EQ(cfg.shelves(), 1600);
  EXPECT_EQ(cfg.discs, 1400);
  EXPECT_EQ(cfg.posts, 40);
  EXPECT_EQ(cfg.carousel.slots, 16);
  EXPECT_EQ(cfg.column_of_player(15), 7);
  EXPECT_EQ(cfg.column_of_player(2), 1);
  EXPECT_EQ(cfg.player_level(3), 201);
  EXPECT_EQ(cfg.player_level(14), 200);
  EXPECT_DOUBLE_EQ(cfg.column_angle_deg(1), 45.0);
  EXPECT_DOUBLE_EQ(cfg.slot_angle_deg(4), 90.0);
  // Its planner section names only the policy; the rest keeps the defaults,
  // and so do the sections it leaves out.
  EXPECT_EQ(cfg.planner.policy, "spt");
  EXPECT_DOUBLE_EQ(cfg.planner.timeout_factor, PlannerSpec{}.timeout_factor);
  EXPECT_EQ(cfg.users.max_active_requests, UsersSpec{}.max_active_requests);
  EXPECT_DOUBLE_EQ(cfg.housekeeper.half_life_h, HousekeeperSpec{}.half_life_h);
  // Its timing follows its geometry: carousel level -1 to the top player at
  // 201 is 202 levels = 5.05 m, so 5.05/1 + 1/2 = 5.55 s; 45 degrees between
  // neighbouring columns is exactly v^2/a, so 2*sqrt(45/180) = 1 s.
  const TimingModel timing{cfg};
  EXPECT_EQ(timing.move(cfg.column.carousel_level, cfg.player_level(15)), 5'550'000);
  EXPECT_EQ(timing.rotate(cfg.column_angle_deg(7), cfg.column_angle_deg(0)), 1'000'000);
}

TEST(PlantConfigLoad, ParsedTextKeepsItsSourceName) {
  const std::string text = R"(
columns: 2
column: {shelves: 10, player_levels: [-2, 10], carousel_level: -1}
gripper: {v_max_m_s: 0.5, a_max_m_s2: 1, shelf_pitch_m: 0.1, pick_s: 1, place_s: 1}
carousel: {slots: 3, v_max_deg_s: 45, a_max_deg_s2: 90}
player: {load_s: 1, eject_s: 1}
matrix: {connect_s: 0.1}
posts: 1
discs: 20
planner: {policy: fifo}
housekeeper: {enabled: false}
)";
  auto result = parse_plant_config(text, "inline-test");
  ASSERT_TRUE(std::holds_alternative<PlantConfig>(result)) << std::get<ConfigError>(result).message();
  const auto& cfg = std::get<PlantConfig>(result);
  EXPECT_EQ(cfg.source, "inline-test");
  EXPECT_EQ(cfg.discs, 20);  // as many discs as shelves is allowed
  EXPECT_EQ(cfg.column.player_levels, (std::vector<int>{-2, 10}));
  EXPECT_EQ(cfg.planner.policy, "fifo");
  EXPECT_FALSE(cfg.housekeeper.enabled);
  EXPECT_DOUBLE_EQ(cfg.gripper.a_max_m_s2, 1.0);  // an integer is a number
}

TEST(PlantConfigValidate, DefaultsAreValid) {
  auto result = validate(PlantConfig{});
  ASSERT_TRUE(std::holds_alternative<PlantConfig>(result)) << std::get<ConfigError>(result).message();
}

TEST(PlantConfigValidate, AcceptsEveryPolicyThePlannerOffers) {
  ASSERT_FALSE(policy_names().empty());
  for (const auto& name : policy_names()) {
    PlantConfig cfg;
    cfg.planner.policy = name;
    EXPECT_TRUE(std::holds_alternative<PlantConfig>(validate(cfg))) << name;
    EXPECT_NE(make_policy(name), nullptr) << name;
  }
}

TEST(PlantConfigValidate, RefusesABadConfigBuiltInCode) {
  PlantConfig cfg;
  cfg.source = "sim-test";
  cfg.gripper.a_max_m_s2 = -2.0;
  auto result = validate(cfg);
  ASSERT_TRUE(std::holds_alternative<ConfigError>(result));
  const auto& error = std::get<ConfigError>(result);
  EXPECT_EQ(error.file, "sim-test");
  EXPECT_EQ(error.key, "gripper.a_max_m_s2");
  EXPECT_EQ(error.message(), "sim-test: gripper.a_max_m_s2: must be greater than 0, got -2");
}

TEST(PlantConfigValidate, RefusesNotANumberBuiltInCode) {
  PlantConfig cfg;
  cfg.carousel.v_max_deg_s = std::numeric_limits<double>::quiet_NaN();
  auto result = validate(cfg);
  ASSERT_TRUE(std::holds_alternative<ConfigError>(result));
  EXPECT_EQ(std::get<ConfigError>(result).key, "carousel.v_max_deg_s");
}

}  // namespace
}  // namespace mhm::core
