// Agent service on its own: reasons add up, and an agent is back in service
// only once none holds.

#include <gtest/gtest.h>

#include "mhm/core/agent_service.hpp"

namespace mhm::core {
namespace {

TEST(AgentService, EveryAgentStartsInService) {
  AgentService s;
  EXPECT_TRUE(s.in_service(carousel()));
  EXPECT_EQ(s.bring_in(carousel(), OutOfService::Operator), std::nullopt);  // never out
}

TEST(AgentService, ReasonsAddUpAndAreLiftedOneByOne) {
  AgentService s;
  const AgentId le = linear_element(2);
  EXPECT_TRUE(s.take_out(le, OutOfService::Operator, "taken out for maintenance"));
  EXPECT_FALSE(s.take_out(le, OutOfService::Dead, "its process is gone"));  // already out
  EXPECT_TRUE(s.out_for(le, OutOfService::Operator));
  EXPECT_TRUE(s.out_for(le, OutOfService::Dead));
  EXPECT_FALSE(s.out_for(le, OutOfService::Faulted));
  EXPECT_EQ(s.why(le), "its process is gone");
  EXPECT_EQ(s.bring_in(le, OutOfService::Dead), false);  // the operator still holds it
  EXPECT_FALSE(s.in_service(le));
  EXPECT_EQ(s.bring_in(le, OutOfService::Operator), true);
  EXPECT_TRUE(s.in_service(le));
  EXPECT_TRUE(s.in_service(linear_element(1)));  // others untouched
}

TEST(AgentService, ARestartedAgentIsTrustedAgain) {
  AgentService s;
  s.take_out(player(4), OutOfService::Faulted, "3 failed actions in a row");
  s.take_out(player(4), OutOfService::Dead, "its process is gone");
  EXPECT_EQ(s.bring_in(player(4), OutOfService::Dead), true);  // the fault goes with it
  EXPECT_FALSE(s.out_for(player(4), OutOfService::Faulted));
}

TEST(AgentService, EveryChangeMovesTheVersion) {
  AgentService s;
  const auto v0 = s.version();
  s.take_out(carousel(), OutOfService::Faulted, "no end-of-action report");
  const auto v1 = s.version();
  EXPECT_NE(v1, v0);
  s.bring_in(carousel(), OutOfService::Operator);
  EXPECT_NE(s.version(), v1);
  EXPECT_STREQ(to_string(OutOfService::Dead), "dead");
}

}  // namespace
}  // namespace mhm::core
