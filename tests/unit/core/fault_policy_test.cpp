// The fault policy on its own: when an agent goes out of service and a disc
// becomes uncertain.

#include <gtest/gtest.h>

#include "mhm/core/fault_policy.hpp"

namespace mhm::core {
namespace {

Action pick(AgentId agent, DiscId d) {
  Action a;
  a.id = 42;
  a.kind = ActionKind::Pick;
  a.agent = agent;
  a.disc = d;
  return a;
}

TEST(FaultPolicy, ThreeFailuresInARowTakeAnAgentOut) {
  FaultPolicy f(10);
  const Action a = pick(linear_element(0), kNoDisc);
  EXPECT_EQ(f.agent_failed(a, false), std::nullopt);
  EXPECT_EQ(f.agent_failed(a, false), std::nullopt);
  EXPECT_EQ(f.agent_failed(a, false), "3 failed actions in a row");
}

TEST(FaultPolicy, ASuccessOrATrustedRestartCountsAfresh) {
  FaultPolicy f(10);
  const Action a = pick(linear_element(0), kNoDisc);
  f.agent_failed(a, false);
  f.agent_failed(a, false);
  f.on_success(a);
  EXPECT_EQ(f.agent_failed(a, false), std::nullopt);
  f.agent_failed(a, false);
  f.trust(a.agent);
  EXPECT_EQ(f.agent_failed(a, false), std::nullopt);
}

TEST(FaultPolicy, AnUnreportedActionTakesItsAgentOutAndMakesItsDiscUncertain) {
  FaultPolicy f(10);
  const Action a = pick(carousel(), 4);
  EXPECT_EQ(f.agent_failed(a, true), "no end-of-action report for action 42");
  EXPECT_EQ(f.disc_failed(a, true), "");
  EXPECT_TRUE(f.uncertain(4));
  EXPECT_EQ(f.uncertain_discs(), (std::vector<DiscId>{4}));
}

TEST(FaultPolicy, ThreeFailuresOnADiscByAnyAgentsMakeItUncertainOnce) {
  FaultPolicy f(10);
  EXPECT_EQ(f.disc_failed(pick(linear_element(0), 7), false), std::nullopt);
  EXPECT_EQ(f.disc_failed(pick(linear_element(1), 7), false), std::nullopt);
  const auto why = f.disc_failed(pick(linear_element(0), 7), false);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("disc 7: 3 failed actions in a row"), std::string::npos);
  EXPECT_TRUE(f.uncertain(7));
  EXPECT_EQ(f.disc_failed(pick(linear_element(0), 7), false), std::nullopt);  // said once
  f.set_uncertain(7, false);                                                  // an audit found it
  EXPECT_FALSE(f.uncertain(7));
  EXPECT_EQ(f.disc_failed(pick(linear_element(0), 7), false), std::nullopt);  // counting afresh
  EXPECT_FALSE(f.uncertain(99));                                              // no such disc
}

}  // namespace
}  // namespace mhm::core
