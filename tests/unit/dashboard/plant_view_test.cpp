// The dashboard's view of the plant, fed by hand (label unit).
#include "mhm/dashboard/plant_view.hpp"

#include <gtest/gtest.h>

#include "mhm/core/requests.hpp"
#include "token.hpp"

namespace mhm::dashboard {
namespace {

using namespace std::chrono_literals;

wire::RequestStatus request(std::uint64_t id, core::RequestState state, std::int64_t accepted, std::int64_t playing) {
  wire::RequestStatus s;
  s.id(id);
  s.user("ana");
  s.disc(7);
  s.post(2);
  s.player(playing > 0 ? 3 : -1);
  s.state(static_cast<std::uint8_t>(state));
  s.accepted_at_us(accepted);
  s.playing_at_us(playing);
  return s;
}

wire::AgentStatus gripper(int column, int level) {
  wire::AgentStatus s;
  s.kind(static_cast<std::uint8_t>(core::AgentKind::LinearElement));
  s.index(column);
  s.level(level);
  s.holding(-1);
  return s;
}

TEST(PlantView, TheQueueHoldsOpenRequestsWithTheirWait) {
  PlantView v(core::PlantConfig{}, 1.0);
  const auto t0 = WallClock::now();
  wire::PlantSnapshot snap;
  snap.time_us(20'000'000);
  v.on_snapshot(snap, t0);
  v.on_request_status(request(1, core::RequestState::Queued, 5'000'000, 0));
  const auto state = v.state_json(t0 + 1s);
  ASSERT_EQ(state["queue"].size(), 1u);
  EXPECT_EQ(state["queue"][0]["user"], "ana");
  EXPECT_EQ(state["queue"][0]["state"], "queued");
  EXPECT_DOUBLE_EQ(state["queue"][0]["wait_s"].get<double>(),
                   16.0);  // plant time 21 s, accepted at 5 s
  v.on_request_status(request(1, core::RequestState::Done, 5'000'000, 9'000'000));
  EXPECT_TRUE(v.state_json(t0)["queue"].empty());
  EXPECT_EQ(v.state_json(t0)["figures"]["recent_waits_s"][0], 4.0);
}

// A snapshot with player 4 out of service, and why when the manager says.
wire::PlantSnapshot player4_out(const std::string& why = "") {
  wire::PlantSnapshot snap;
  wire::AgentRef p4;
  p4.kind(static_cast<std::uint8_t>(core::AgentKind::Player));
  p4.index(4);
  snap.out_of_service().push_back(p4);
  if (!why.empty()) snap.out_of_service_why().push_back(why);
  return snap;
}

wire::AgentStatus player_status(int p) {
  wire::AgentStatus s;
  s.kind(static_cast<std::uint8_t>(core::AgentKind::Player));
  s.index(p);
  return s;
}

std::string reason_of(const PlantView& v, const std::string& agent) {
  const auto state = v.state_json(WallClock::now());
  for (const auto& a : state["agents"])
    if (a["agent"] == agent) return a.value("reason", std::string("in service"));
  return "absent";
}

TEST(PlantView, AnAgentOutOfServiceSaysWhy) {
  PlantView v(core::PlantConfig{}, 1.0);
  v.on_snapshot(player4_out(), WallClock::now());
  const auto reason = [&] { return reason_of(v, "player/4"); };
  EXPECT_EQ(reason(), "not yet seen");
  const wire::AgentStatus s = player_status(4);
  v.on_agent_status(s);
  v.on_agent_gone(core::player(4));
  EXPECT_EQ(reason(), "its process is gone (liveliness lost)");
  v.on_agent_status(s);
  v.on_operator_service(core::player(4), false);
  EXPECT_EQ(reason(), "taken out of service by an operator");
}

TEST(PlantView, TheManagersReasonWinsOverWhatTheViewInfers) {
  PlantView v(core::PlantConfig{}, 1.0);
  v.on_agent_status(player_status(4));
  v.on_agent_gone(core::player(4));  // the view alone would say "gone"
  v.on_snapshot(player4_out("2 failed actions in a row"), WallClock::now());
  EXPECT_EQ(reason_of(v, "player/4"), "2 failed actions in a row");
}

TEST(PlantView, AGripperIsDrawnBetweenItsLevelsDuringAMove) {
  PlantView v(core::PlantConfig{}, 2.0);
  const auto t0 = WallClock::now();
  v.on_agent_status(gripper(1, 10));
  wire::Command move;
  move.action_id(5);
  move.agent().kind(static_cast<std::uint8_t>(core::AgentKind::LinearElement));
  move.agent().index(1);
  move.kind(static_cast<std::uint8_t>(core::ActionKind::Move));
  move.level(50);
  move.estimate_us(2'000'000);  // 1 s of wall time at twice real time
  v.on_command(move, t0);
  EXPECT_TRUE(v.moving(t0 + 500ms));
  EXPECT_DOUBLE_EQ(v.state_json(t0 + 500ms)["columns"][1]["level"].get<double>(), 30.0);
  wire::Report done;
  done.action(move);
  done.ok(true);
  v.on_agent_status(gripper(1, 50));
  v.on_report(done);
  EXPECT_DOUBLE_EQ(v.state_json(t0 + 600ms)["columns"][1]["level"].get<double>(), 50.0);
}

TEST(PlantView, MetricsArePrometheusText) {
  PlantView v(core::PlantConfig{}, 1.0);
  v.on_snapshot(wire::PlantSnapshot{}, WallClock::now());
  v.on_request_status(request(1, core::RequestState::Playing, 1'000'000, 4'000'000));
  v.on_request_status(request(2, core::RequestState::Abandoned, 1'000'000, 0));
  const auto text = v.metrics_text();
  EXPECT_NE(text.find("mhm_requests{state=\"playing\"} 1\n"), std::string::npos);
  EXPECT_NE(text.find("mhm_requests_ended_total{state=\"abandoned\"} 1\n"), std::string::npos);
  EXPECT_NE(text.find("mhm_wait_seconds_bucket{le=\"5\"} 1\n"), std::string::npos);
  EXPECT_NE(text.find("mhm_wait_seconds_count 1\n"), std::string::npos);
  EXPECT_NE(text.find("# TYPE mhm_agents_in_service gauge\nmhm_agents_in_service 22\n"), std::string::npos);
}

TEST(Token, ComparedWholeAndExactly) {
  EXPECT_TRUE(tokens_equal("s3cret", "s3cret"));
  EXPECT_FALSE(tokens_equal("s3cre", "s3cret"));
  EXPECT_FALSE(tokens_equal("s3cretX", "s3cret"));
  EXPECT_FALSE(tokens_equal("", "s3cret"));
  EXPECT_FALSE(tokens_equal("S3cret", "s3cret"));
}

}  // namespace
}  // namespace mhm::dashboard
