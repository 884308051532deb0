// Names of the core vocabulary: what logs, mhmctl and the wire show.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {
namespace {

TEST(AgentNames, ToString) {
  EXPECT_EQ(to_string(linear_element(2)), "linear_element/2");
  EXPECT_EQ(to_string(carousel()), "carousel");
  EXPECT_EQ(to_string(player(7)), "player/7");
  EXPECT_EQ(to_string(switching_matrix()), "switching_matrix");
}

TEST(AgentNames, ParseIsTheInverse) {
  for (const AgentId a :
       {linear_element(0), linear_element(4), carousel(), player(0), player(14), switching_matrix()}) {
    AgentId parsed{AgentKind::SwitchingMatrix, 99};
    ASSERT_TRUE(parse_agent(to_string(a), parsed)) << to_string(a);
    EXPECT_EQ(parsed, a);
  }
}

TEST(AgentNames, ParseAcceptsTheShortName) {
  AgentId parsed;
  ASSERT_TRUE(parse_agent("le/2", parsed));
  EXPECT_EQ(parsed, linear_element(2));
}

TEST(AgentNames, ParseRefusesWhatNamesNoAgent) {
  for (const char* text : {"", "player", "player/", "player/x", "player/7x", "player/-1", "carousel/1",
                           "switching_matrix/0", "robot/1", "le", "Player/7", "linear_element/99999999999"}) {
    AgentId parsed = carousel();
    EXPECT_FALSE(parse_agent(text, parsed)) << text;
    EXPECT_EQ(parsed, carousel()) << "changed by a failed parse of " << text;
  }
}

TEST(PlaceNames, ToString) {
  EXPECT_EQ(to_string(shelf_place(3, 41)), "shelf 3/41");
  EXPECT_EQ(to_string(gripper_place(3)), "gripper 3");
  EXPECT_EQ(to_string(slot_place(4)), "carousel slot 4");
  EXPECT_EQ(to_string(player_place(2, 7)), "player 7");
  EXPECT_EQ(to_string(Place{}), "nowhere");
}

TEST(ActionNames, ToString) {
  EXPECT_STREQ(to_string(ActionKind::Move), "move");
  EXPECT_STREQ(to_string(ActionKind::Pick), "pick");
  EXPECT_STREQ(to_string(ActionKind::Place), "place");
  EXPECT_STREQ(to_string(ActionKind::Rotate), "rotate");
  EXPECT_STREQ(to_string(ActionKind::Load), "load");
  EXPECT_STREQ(to_string(ActionKind::Play), "play");
  EXPECT_STREQ(to_string(ActionKind::Eject), "eject");
  EXPECT_STREQ(to_string(ActionKind::Connect), "connect");
  EXPECT_STREQ(to_string(ActionKind::Disconnect), "disconnect");
}

TEST(RequestStateNames, ToStringAndFinality) {
  struct Case {
    RequestState state;
    const char* name;
    bool final;
  };
  for (const auto& c :
       {Case{RequestState::Queued, "queued", false}, Case{RequestState::Assigned, "assigned", false},
        Case{RequestState::Executing, "executing", false}, Case{RequestState::Playing, "playing", false},
        Case{RequestState::Done, "done", true}, Case{RequestState::Rejected, "rejected", true},
        Case{RequestState::Cancelled, "cancelled", true}, Case{RequestState::Abandoned, "abandoned", true},
        Case{RequestState::Failed, "failed", true}}) {
    EXPECT_STREQ(to_string(c.state), c.name);
    EXPECT_EQ(is_final(c.state), c.final) << c.name;
  }
}

TEST(RejectReasonNames, SnakeCaseAndDistinct) {
  EXPECT_STREQ(to_string(RejectReason::UnknownDisc), "unknown_disc");
  EXPECT_STREQ(to_string(RejectReason::DiscBusy), "disc_busy");
  EXPECT_STREQ(to_string(RejectReason::UserDisqualified), "user_disqualified");
  EXPECT_STREQ(to_string(RejectReason::Malformed), "malformed");
  std::set<std::string> names;
  const int last = static_cast<int>(RejectReason::Malformed);
  for (int i = 0; i <= last; ++i) {
    const std::string name = to_string(static_cast<RejectReason>(i));
    EXPECT_NE(name, "unknown") << i;
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos) << name;
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(last + 1));
}

}  // namespace
}  // namespace mhm::core
