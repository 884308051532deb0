// Core <-> wire conversions: round trips, and every malformed field refused
// with a text naming it.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mhm/wire/convert.hpp"

namespace mhm::wire {
namespace {

core::PlantConfig plant() { return core::PlantConfig{}; }  // 5 columns, 15 players, 480 discs

core::Action pick_from_shelf() {
  core::Action a;
  a.id = 42;
  a.kind = core::ActionKind::Pick;
  a.agent = core::linear_element(3);
  a.level = 17;
  a.place = core::shelf_place(3, 17);
  a.disc = 88;
  a.estimate = 1'500'000;
  return a;
}

template <class T>
std::string refusal(const Checked<T>& c) {
  EXPECT_EQ(value(c), nullptr);
  return error(c);
}

TEST(Convert, ActionRoundTripsThroughCommand) {
  core::Action a = pick_from_shelf();
  a.angle_deg = 72.0;
  a.player = 10;
  a.post = 29;
  a.causes = {40, 41};
  const auto back = from_wire(to_wire(a), plant());
  ASSERT_NE(value(back), nullptr) << error(back);
  const core::Action& b = std::get<0>(back);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.kind, a.kind);
  EXPECT_EQ(b.agent, a.agent);
  EXPECT_EQ(b.level, a.level);
  EXPECT_EQ(b.place, a.place);
  EXPECT_EQ(b.angle_deg, a.angle_deg);
  EXPECT_EQ(b.disc, a.disc);
  EXPECT_EQ(b.player, a.player);
  EXPECT_EQ(b.post, a.post);
  EXPECT_EQ(b.estimate, a.estimate);
  EXPECT_EQ(b.causes, a.causes);
}

TEST(Convert, CausesPastTheWiresBoundKeepTheLatest) {
  core::Action a = pick_from_shelf();
  for (core::ActionId id = 30; id > 20; --id) a.causes.push_back(id);
  const auto back = from_wire(to_wire(a), plant());
  ASSERT_NE(value(back), nullptr) << error(back);
  EXPECT_EQ(std::get<0>(back).causes, (std::vector<core::ActionId>{23, 24, 25, 26, 27, 28, 29, 30}));
}

TEST(Convert, RefusesTooManyOrSenselessCauses) {
  Command c = to_wire(pick_from_shelf());
  c.causes(std::vector<uint64_t>(9, 7));
  EXPECT_NE(refusal(from_wire(c, plant())).find("9 causes, at most 8"), std::string::npos);
  c.causes({0});
  EXPECT_NE(refusal(from_wire(c, plant())).find("cause 0 is not another action"), std::string::npos);
  c.causes({42});
  EXPECT_NE(refusal(from_wire(c, plant())).find("cause 42 is not another action"), std::string::npos);
}

TEST(Convert, EveryAgentAndPlaceKindRoundTrips) {
  const auto cfg = plant();
  for (core::AgentId id : {core::linear_element(4), core::carousel(), core::player(14), core::switching_matrix()}) {
    const auto back = from_wire(to_wire(id), cfg);
    ASSERT_NE(value(back), nullptr) << error(back);
    EXPECT_EQ(std::get<0>(back), id);
  }
  for (core::Place p : {core::Place{}, core::shelf_place(0, 99), core::gripper_place(2), core::slot_place(9),
                        core::player_place(4, 14)}) {
    const auto back = from_wire(to_wire(p), cfg);
    ASSERT_NE(value(back), nullptr) << error(back);
    EXPECT_EQ(std::get<0>(back), p);
  }
}

TEST(Convert, ReportEchoesItsCommand) {
  const core::Action a = pick_from_shelf();
  const core::ActionReport r{a.id, a.agent, false, "shelf 3/17 is empty"};
  const auto back = from_wire(to_wire(a, r), plant());
  ASSERT_NE(value(back), nullptr) << error(back);
  EXPECT_EQ(std::get<0>(back).action.disc, 88);
  EXPECT_EQ(std::get<0>(back).report.id, 42u);
  EXPECT_EQ(std::get<0>(back).report.agent, core::linear_element(3));
  EXPECT_FALSE(std::get<0>(back).report.ok);
  EXPECT_EQ(std::get<0>(back).report.reason, "shelf 3/17 is empty");
}

TEST(Convert, LongReasonIsCutNotOverflowed) {
  const core::Action a = pick_from_shelf();
  const core::ActionReport r{a.id, a.agent, false, std::string(1000, 'x')};
  const auto back = from_wire(to_wire(a, r), plant());
  ASSERT_NE(value(back), nullptr);
  EXPECT_LE(std::get<0>(back).report.reason.size(), 256u);
  EXPECT_GE(std::get<0>(back).report.reason.size(), 255u);
}

TEST(Convert, RefusesUnknownEnums) {
  const auto cfg = plant();
  Command c = to_wire(pick_from_shelf());
  c.kind(9);
  EXPECT_NE(refusal(from_wire(c, cfg)).find("action kind 9 is unknown"), std::string::npos);
  c = to_wire(pick_from_shelf());
  c.agent().kind(4);
  EXPECT_NE(refusal(from_wire(c, cfg)).find("agent kind 4"), std::string::npos);
  c = to_wire(pick_from_shelf());
  c.place().kind(200);
  EXPECT_NE(refusal(from_wire(c, cfg)).find("place kind 200"), std::string::npos);
}

TEST(Convert, RefusesOutOfRangeIds) {
  const auto cfg = plant();
  auto with = [](auto change) {
    Command c = to_wire(pick_from_shelf());
    change(c);
    return c;
  };
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.agent().index(5); }), cfg)).find("agent index 5"),
            std::string::npos);
  EXPECT_NE(
      refusal(from_wire(with([](Command& c) { c.agent(to_wire(core::player(15))); }), cfg)).find("agent index 15"),
      std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) {
                                c.agent(to_wire(core::AgentId{core::AgentKind::Carousel, 1}));
                              }),
                              cfg))
                .find("agent index 1"),
            std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.disc(480); }), cfg)).find("disc 480"), std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.disc(-2); }), cfg)).find("disc -2"), std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.post(30); }), cfg)).find("post 30"), std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.player(99); }), cfg)).find("player 99"), std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.level(10000); }), cfg)).find("level 10000"), std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.place(to_wire(core::shelf_place(3, 100))); }), cfg))
                .find("shelf level 100"),
            std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.place(to_wire(core::slot_place(10))); }), cfg))
                .find("carousel slot 10"),
            std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.place(to_wire(core::player_place(0, 14))); }), cfg))
                .find("not in column 0"),
            std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.angle_deg(std::nan("")); }), cfg)).find("angle"),
            std::string::npos);
  EXPECT_NE(refusal(from_wire(with([](Command& c) { c.estimate_us(-1); }), cfg)).find("estimate"), std::string::npos);
}

TEST(Convert, PlayerLevelsAndCarouselPortAreValidLevels) {
  core::PlantConfig cfg = plant();
  Command c = to_wire(pick_from_shelf());
  c.level(cfg.column.player_levels.back());
  EXPECT_NE(value(from_wire(c, cfg)), nullptr);
  c.level(cfg.column.carousel_level);
  EXPECT_NE(value(from_wire(c, cfg)), nullptr);
}

TEST(Convert, RangesFollowTheConfig) {
  core::PlantConfig cfg = plant();
  cfg.columns = 8;
  cfg.column.shelves = 200;
  Command c = to_wire(pick_from_shelf());
  c.agent().index(7);
  c.place(to_wire(core::shelf_place(7, 150)));
  c.level(150);
  EXPECT_NE(value(from_wire(c, cfg)), nullptr) << error(from_wire(c, cfg));
  EXPECT_EQ(value(from_wire(c, plant())), nullptr);
}

TEST(Convert, RequestStatusRoundTripsAndRefusesUnknownState) {
  core::RequestStatus s;
  s.id = 7;
  s.user = "ana";
  s.post = 3;
  s.disc = 100;
  s.state = core::RequestState::Playing;
  s.reason = "";
  s.player = 4;
  s.accepted_at = 10;
  s.playing_at = 20;
  s.changed_at = 20;
  const auto back = from_wire(to_wire(s), plant());
  ASSERT_NE(value(back), nullptr) << error(back);
  EXPECT_EQ(std::get<0>(back).id, 7u);
  EXPECT_EQ(std::get<0>(back).user, "ana");
  EXPECT_EQ(std::get<0>(back).state, core::RequestState::Playing);
  EXPECT_EQ(std::get<0>(back).player, 4);
  EXPECT_EQ(std::get<0>(back).playing_at, 20);

  RequestStatus w = to_wire(s);
  w.state(9);
  EXPECT_NE(refusal(from_wire(w, plant())).find("state 9"), std::string::npos);
  w = to_wire(s);
  w.disc(5000);
  EXPECT_NE(refusal(from_wire(w, plant())).find("disc 5000"), std::string::npos);
}

}  // namespace
}  // namespace mhm::wire
