#include "mhm/sim/devices.hpp"

#include "mhm/agents/faulty_device.hpp"

#include <gtest/gtest.h>

namespace mhm::sim {
namespace {

using core::ActionKind;
using core::PlayerMode;

// The default plant: 5 columns of 100 shelves, players at levels 100..102,
// the carousel port at level -1, disc d on shelf (d % 5, d / 5).
class DevicesTest : public ::testing::Test {
 protected:
  DevicesTest() : plant(cfg) {}

  Device& gripper(int c) { return *devices[static_cast<std::size_t>(c)]; }
  Device& carousel() { return *devices[5]; }
  Device& player(int p) { return *devices[static_cast<std::size_t>(6 + p)]; }
  Device& matrix() { return *devices[21]; }
  // Column c's gripper behind fault injection, from here on.
  agents::FaultyDevice& faulty_gripper(int c) {
    auto& d = devices[static_cast<std::size_t>(c)];
    auto wrapped = std::make_unique<agents::FaultyDevice>(std::move(d));
    auto& out = *wrapped;
    d = std::move(wrapped);
    return out;
  }

  Action act(ActionKind k, AgentId agent) {
    Action a;
    a.id = ++next_id;
    a.kind = k;
    a.agent = agent;
    return a;
  }
  Action move(int c, int level) {
    Action a = act(ActionKind::Move, core::linear_element(c));
    a.level = level;
    return a;
  }
  Action pick(int c, core::Place p, DiscId d = core::kNoDisc) {
    Action a = act(ActionKind::Pick, core::linear_element(c));
    a.place = p;
    a.disc = d;
    return a;
  }
  Action place(int c, core::Place p, DiscId d = core::kNoDisc) {
    Action a = act(ActionKind::Place, core::linear_element(c));
    a.place = p;
    a.disc = d;
    return a;
  }
  Action rotate(double deg) {
    Action a = act(ActionKind::Rotate, core::carousel());
    a.angle_deg = deg;
    return a;
  }
  Action player_action(ActionKind k, int p) { return act(k, core::player(p)); }
  Action connect(ActionKind k, int post, int p) {
    Action a = act(k, core::switching_matrix());
    a.post = post;
    a.player = p;
    return a;
  }

  // begin + end; returns the refusal or failure reason, empty when it worked.
  std::string run(Device& d, const Action& a) {
    const Begun b = d.begin(a, plant);
    if (!b.ok) return b.reason;
    auto failed = d.end(a, plant);
    return failed ? *failed : "";
  }
  std::string refusal(Device& d, const Action& a) {
    const Begun b = d.begin(a, plant);
    EXPECT_FALSE(b.ok) << "accepted " << core::to_string(a.kind);
    return b.reason;
  }

  core::PlantConfig cfg{};
  PhysicalPlant plant;
  std::vector<std::unique_ptr<Device>> devices = make_devices(cfg);
  core::ActionId next_id{0};
};

TEST_F(DevicesTest, OneDevicePerAgentInPlantOrder) {
  ASSERT_EQ(devices.size(), 22u);
  EXPECT_EQ(gripper(4).id(), core::linear_element(4));
  EXPECT_EQ(carousel().id(), core::carousel());
  EXPECT_EQ(player(14).id(), core::player(14));
  EXPECT_EQ(matrix().id(), core::switching_matrix());
  EXPECT_THROW(make_device(core::player(15), cfg), std::invalid_argument);
}

TEST_F(DevicesTest, MoveTakesTheTimeFromTheTrueLevel) {
  const Action a = move(0, 50);
  const Begun b = gripper(0).begin(a, plant);
  ASSERT_TRUE(b.ok) << b.reason;
  EXPECT_EQ(b.duration, plant.timing.move(0, 50));
  EXPECT_TRUE(gripper(0).busy());
  EXPECT_EQ(gripper(0).end(a, plant), std::nullopt);
  EXPECT_EQ(plant.truth.gripper_level(0), 50);
  const Begun again = gripper(0).begin(move(0, 60), plant);
  EXPECT_EQ(again.duration, plant.timing.move(50, 60));
}

TEST_F(DevicesTest, MoveToNowhereIsRefused) {
  EXPECT_NE(refusal(gripper(0), move(0, 500)).find("neither a shelf"), std::string::npos);
}

TEST_F(DevicesTest, PickAndPlaceFollowThePhysicalTruth) {
  EXPECT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 0), 0)), "");
  EXPECT_EQ(plant.truth.gripper(0), 0);
  EXPECT_EQ(plant.truth.shelf(0, 0), core::kNoDisc);
  EXPECT_NE(refusal(gripper(0), pick(0, core::shelf_place(0, 0))).find("already holds disc 0"), std::string::npos);
  EXPECT_EQ(run(gripper(0), place(0, core::shelf_place(0, 0), 0)), "");
  EXPECT_EQ(plant.truth.shelf(0, 0), 0);
}

TEST_F(DevicesTest, ImpossiblePicksAndPlacesAreRefused) {
  EXPECT_NE(refusal(gripper(0), place(0, core::shelf_place(0, 0))).find("gripper is empty"), std::string::npos);
  EXPECT_NE(refusal(gripper(0), pick(0, core::shelf_place(0, 1))).find("is at level 1"), std::string::npos);
  EXPECT_NE(refusal(gripper(0), pick(0, core::shelf_place(1, 0))).find("not a shelf of column 0"), std::string::npos);
  EXPECT_NE(refusal(gripper(0), pick(0, core::shelf_place(0, 0), 5)).find("holds disc 0, not disc 5"),
            std::string::npos);
  ASSERT_EQ(run(gripper(0), move(0, 99)), "");
  EXPECT_NE(refusal(gripper(0), pick(0, core::shelf_place(0, 99))).find("is empty"), std::string::npos);
  ASSERT_EQ(run(gripper(0), move(0, 1)), "");
  ASSERT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 1))), "");
  ASSERT_EQ(run(gripper(0), move(0, 2)), "");
  EXPECT_NE(refusal(gripper(0), place(0, core::shelf_place(0, 2))).find("occupied by disc 10"), std::string::npos);
}

TEST_F(DevicesTest, PlayerCycle) {
  ASSERT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 0))), "");
  ASSERT_EQ(run(gripper(0), move(0, 100)), "");
  EXPECT_NE(refusal(player(0), player_action(ActionKind::Load, 0)).find("no disc on the tray"), std::string::npos);
  ASSERT_EQ(run(gripper(0), place(0, core::player_place(0, 0))), "");
  EXPECT_EQ(plant.truth.player_mode(0), PlayerMode::Tray);
  EXPECT_NE(refusal(player(0), player_action(ActionKind::Eject, 0)).find("not loaded"), std::string::npos);
  const Action load = player_action(ActionKind::Load, 0);
  EXPECT_EQ(player(0).begin(load, plant).duration, plant.timing.load());
  EXPECT_EQ(player(0).end(load, plant), std::nullopt);
  EXPECT_NE(refusal(gripper(0), pick(0, core::player_place(0, 0))).find("not ejected"), std::string::npos);
  ASSERT_EQ(run(player(0), player_action(ActionKind::Play, 0)), "");
  EXPECT_EQ(plant.truth.player_mode(0), PlayerMode::Playing);
  ASSERT_EQ(run(player(0), player_action(ActionKind::Eject, 0)), "");
  ASSERT_EQ(run(gripper(0), pick(0, core::player_place(0, 0), 0)), "");
  EXPECT_EQ(plant.truth.player_mode(0), PlayerMode::Empty);
}

TEST_F(DevicesTest, PlayerOfAnotherColumnIsOutOfReach) {
  ASSERT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 0))), "");
  ASSERT_EQ(run(gripper(0), move(0, 100)), "");
  EXPECT_NE(refusal(gripper(0), place(0, core::player_place(1, 3))).find("not a player of column 0"),
            std::string::npos);
}

TEST_F(DevicesTest, CarouselHandOffNeedsAlignmentAndStillness) {
  // Columns stand at 0, 72, ... deg; slot s at 36 s + carousel angle.
  ASSERT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 0))), "");
  ASSERT_EQ(run(gripper(0), move(0, -1)), "");
  ASSERT_EQ(run(carousel(), rotate(18.0)), "");
  EXPECT_NE(refusal(gripper(0), place(0, core::slot_place(0))).find("not aligned"), std::string::npos);
  const Action back = rotate(0.0);
  ASSERT_TRUE(carousel().begin(back, plant).ok);
  EXPECT_NE(refusal(gripper(0), place(0, core::slot_place(0))).find("rotating"), std::string::npos);
  ASSERT_EQ(carousel().end(back, plant), std::nullopt);

  const Action put = place(0, core::slot_place(0));
  ASSERT_TRUE(gripper(0).begin(put, plant).ok);
  EXPECT_TRUE(plant.engaged_with_carousel[0]);
  EXPECT_NE(refusal(carousel(), rotate(72.0)).find("engaged"), std::string::npos);
  ASSERT_EQ(gripper(0).end(put, plant), std::nullopt);
  EXPECT_FALSE(plant.engaged_with_carousel[0]);
  EXPECT_EQ(plant.truth.slot(0), 0);

  // Slot 0 now faces column 1 (at 72 deg); its gripper takes the disc.
  const Action turn = rotate(72.0);
  EXPECT_EQ(carousel().begin(turn, plant).duration, plant.timing.rotate(0.0, 72.0));
  ASSERT_EQ(carousel().end(turn, plant), std::nullopt);
  ASSERT_EQ(run(gripper(1), move(1, -1)), "");
  EXPECT_EQ(run(gripper(1), pick(1, core::slot_place(0), 0)), "");
  EXPECT_EQ(plant.truth.gripper(1), 0);
}

TEST_F(DevicesTest, SwitchingMatrixRefusesDoubleConnections) {
  ASSERT_EQ(run(matrix(), connect(ActionKind::Connect, 3, 7)), "");
  EXPECT_NE(refusal(matrix(), connect(ActionKind::Connect, 3, 8)).find("already connected"), std::string::npos);
  EXPECT_NE(refusal(matrix(), connect(ActionKind::Connect, 4, 7)).find("player 7 is already connected"),
            std::string::npos);
  EXPECT_NE(refusal(matrix(), connect(ActionKind::Disconnect, 3, 8)).find("not connected"), std::string::npos);
  EXPECT_NE(refusal(matrix(), connect(ActionKind::Connect, 99, 1)).find("unknown post"), std::string::npos);
  EXPECT_EQ(run(matrix(), connect(ActionKind::Disconnect, 3, 7)), "");
  EXPECT_EQ(plant.truth.post_player(3), -1);
}

TEST_F(DevicesTest, WrongAgentWrongKindAndBusyAreRefused) {
  EXPECT_NE(refusal(gripper(1), move(0, 3)).find("sent to linear_element/1"), std::string::npos);
  EXPECT_NE(refusal(player(0), act(ActionKind::Move, core::player(0))).find("cannot"), std::string::npos);
  const Action a = move(0, 10);
  ASSERT_TRUE(gripper(0).begin(a, plant).ok);
  EXPECT_NE(refusal(gripper(0), move(0, 20)).find("busy"), std::string::npos);
  EXPECT_EQ(gripper(0).end(a, plant), std::nullopt);
}

TEST_F(DevicesTest, FailNextFailsAtTheEndWithoutEffect) {
  faulty_gripper(0).inject(agents::Fault::FailNext);
  const std::string why = run(gripper(0), pick(0, core::shelf_place(0, 0)));
  EXPECT_NE(why.find("injected"), std::string::npos);
  EXPECT_EQ(plant.truth.shelf(0, 0), 0);
  EXPECT_EQ(plant.truth.gripper(0), core::kNoDisc);
  EXPECT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 0))), "") << "the fault is spent";
}

TEST_F(DevicesTest, HangNextNeverEndsAndFreesTheDevice) {
  faulty_gripper(0).inject(agents::Fault::HangNext);
  const Begun b = gripper(0).begin(move(0, 30), plant);
  EXPECT_TRUE(b.ok);
  EXPECT_TRUE(b.hangs);
  EXPECT_FALSE(gripper(0).busy());
  EXPECT_EQ(plant.truth.gripper_level(0), 0);
  EXPECT_EQ(run(gripper(0), move(0, 30)), "");
}

TEST_F(DevicesTest, JamRefusesEverything) {
  ASSERT_EQ(run(gripper(0), pick(0, core::shelf_place(0, 0))), "");
  agents::FaultyDevice& faulty = faulty_gripper(0);
  faulty.inject(agents::Fault::Jam);
  EXPECT_NE(refusal(gripper(0), move(0, 5)).find("jammed"), std::string::npos);
  EXPECT_EQ(plant.truth.gripper(0), 0) << "still holding its disc";
  EXPECT_NE(refusal(gripper(0), move(1, 5)).find("sent to"), std::string::npos) << "routing comes first";
  faulty.inject(agents::Fault::None);
  EXPECT_EQ(run(gripper(0), move(0, 5)), "");
}

}  // namespace
}  // namespace mhm::sim
