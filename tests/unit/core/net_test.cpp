// The procedural net on its own: chains per agent, explicit arcs, removal
// that keeps order.

#include <gtest/gtest.h>

#include "mhm/core/procedural_net.hpp"

namespace mhm::core {
namespace {

Action act(AgentId a) {
  Action x;
  x.agent = a;
  return x;
}

TEST(ProceduralNet, ChainsActionsOfOneAgent) {
  ProceduralNet net;
  const NodeId a = net.add(act(linear_element(0)), 1, {}, {linear_element(0)});
  const NodeId b = net.add(act(linear_element(0)), 1, {}, {linear_element(0)});
  const NodeId c = net.add(act(linear_element(1)), 2, {}, {linear_element(1)});
  EXPECT_EQ(net.ready(), (std::set<NodeId>{a, c}));
  net.mark_sent(a, 0, 10);
  EXPECT_EQ(net.waiting_on(linear_element(0)), 1);
  net.complete(a);
  EXPECT_EQ(net.ready(), (std::set<NodeId>{b, c}));
}

TEST(ProceduralNet, CrossAgentArcsHoldTheHandOff) {
  ProceduralNet net;
  const NodeId rotate = net.add(act(carousel()), 1, {}, {carousel()});
  const NodeId move = net.add(act(linear_element(3)), 1, {}, {linear_element(3)});
  const std::vector<NodeId> after{rotate};
  const NodeId pick = net.add(act(linear_element(3)), 1, after, {linear_element(3), carousel()});
  EXPECT_EQ(net.ready(), (std::set<NodeId>{rotate, move}));
  net.mark_sent(move, 0, 1);
  net.complete(move);
  EXPECT_FALSE(net.ready().contains(pick));  // the rotation has not ended
  net.mark_sent(rotate, 0, 1);
  net.complete(rotate);
  EXPECT_TRUE(net.ready().contains(pick));
  EXPECT_EQ(net.last_on(carousel()), pick);  // the pick holds the carousel
}

TEST(ProceduralNet, AnActionIsSentWithItsPeersEndsAsCauses) {
  ProceduralNet net;
  const NodeId rotate = net.add(act(carousel()), 1, {}, {carousel()});
  const NodeId move = net.add(act(linear_element(3)), 1, {}, {linear_element(3)});
  const NodeId failed = net.add(act(player(9)), 1, {}, {player(9)});
  const std::vector<NodeId> after{rotate, failed};
  const NodeId pick = net.add(act(linear_element(3)), 1, after, {linear_element(3), carousel()});
  for (NodeId id : {rotate, move, failed}) net.mark_sent(id, 0, 1);
  net.complete(move);
  net.complete(rotate);
  net.remove(failed);  // not an end that enables anything
  ASSERT_TRUE(net.ready().contains(pick));
  const Action sent = net.with_causes(pick);
  EXPECT_EQ(sent.id, pick);
  EXPECT_EQ(sent.causes, (std::vector<ActionId>{rotate})) << "its own agent's move is no cause";
}

TEST(ProceduralNet, RemovingANodeKeepsTheOrderOfWhatFollows) {
  ProceduralNet net;
  const NodeId a = net.add(act(player(0)), 1, {}, {player(0)});
  const NodeId b = net.add(act(player(0)), 2, {}, {player(0)});
  const NodeId c = net.add(act(player(0)), 3, {}, {player(0)});
  net.remove(b);
  EXPECT_EQ(net.find(c)->parents, (std::vector<NodeId>{a}));
  net.remove(c);
  EXPECT_EQ(net.last_on(player(0)), a);
  net.remove(a);
  EXPECT_EQ(net.last_on(player(0)), 0u);
  EXPECT_TRUE(net.empty());
}

}  // namespace
}  // namespace mhm::core
