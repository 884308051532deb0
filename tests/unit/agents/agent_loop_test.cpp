// The agent's loop (agent_loop.hpp) fed events and the time, on the simulated
// devices: no DDS, no clock. Commands held for their causes, peers' reports
// mirrored, interlocks, holds that time out into refusals.
#include "mhm/agents/agent_loop.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "mhm/sim/devices.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/partitions.hpp"

namespace mhm::agents {
namespace {

using core::ActionKind;
using std::chrono::milliseconds;

// The default plant: 5 columns, players 0..2 on column 0, disc d on shelf
// (d % 5, d / 5); the carousel port at level -1.
class AgentLoopTest : public ::testing::Test {
 protected:
  static constexpr auto kWait = milliseconds(1500);

  AgentLoop make(core::AgentId id) {
    LoopOptions o;
    o.time_scale = 50.0;
    o.cause_wait = kWait;
    return AgentLoop(id, cfg, o, sim::make_device(id, cfg));
  }
  core::Action act(ActionKind k, core::AgentId agent) {
    core::Action a;
    a.id = ++next_id;
    a.kind = k;
    a.agent = agent;
    return a;
  }
  // Gripper 0 places disc 0 on player 0's tray (it picked it from shelf 0 of
  // column 0 before, and moved to the player's level).
  core::Action place_on_tray() {
    core::Action a = act(ActionKind::Place, core::linear_element(0));
    a.place = core::player_place(0, 0);
    a.level = cfg.player_level(0);
    a.disc = 0;
    return a;
  }
  core::Action pick_at_port(int column, int slot) {
    core::Action a = act(ActionKind::Pick, core::linear_element(column));
    a.place = core::slot_place(slot);
    a.level = cfg.column.carousel_level;
    return a;
  }
  core::Action rotate(double deg) {
    core::Action a = act(ActionKind::Rotate, core::carousel());
    a.angle_deg = deg;
    return a;
  }
  // The reports in `out`: "id ok" or "id refused: reason".
  static std::vector<std::string> reports(const Outbox& out) {
    std::vector<std::string> r;
    for (const auto& w : out.reports)
      r.push_back(std::to_string(w.action().action_id()) + (w.ok() ? " ok" : " refused: " + w.reason().to_string()));
    return r;
  }

  core::PlantConfig cfg;
  core::ActionId next_id{100};
  Clock::time_point t0{};
};

TEST_F(AgentLoopTest, ACommandIsHeldForItsCauseAndReleasedByThePeersReport) {
  AgentLoop player = make(core::player(0));
  const core::Action place = place_on_tray();
  core::Action load = act(ActionKind::Load, core::player(0));
  load.causes = {place.id};

  // The manager heard the place's report first: the load reaches the player
  // before the report does, and the tray is still empty in its mirror.
  player.command(load, t0);
  EXPECT_TRUE(reports(player.take()).empty()) << "held, not refused";
  EXPECT_EQ(player.waiting(), 1u);
  EXPECT_EQ(player.next_wake(), t0 + kWait);
  player.tick(t0 + milliseconds(100));
  EXPECT_TRUE(reports(player.take()).empty());

  player.peer_report(place, true, "", t0 + milliseconds(200));
  EXPECT_EQ(player.current_action(), load.id) << "begun on the report";
  EXPECT_EQ(player.waiting(), 0u);
  ASSERT_TRUE(player.next_wake());
  player.tick(*player.next_wake());
  EXPECT_EQ(reports(player.take()), std::vector<std::string>{std::to_string(load.id) + " ok"});
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Loaded);
}

TEST_F(AgentLoopTest, APeersReportIsMirrored) {
  AgentLoop player = make(core::player(0));
  player.peer_report(place_on_tray(), true, "", t0);
  EXPECT_EQ(player.plant().truth.player_disc(0), 0);
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Tray);
  EXPECT_TRUE(player.take().status_changed) << "a disc on our tray is our own part";

  // A failed report changes nothing.
  AgentLoop other = make(core::player(1));
  core::Action place = place_on_tray();
  place.place = core::player_place(0, 1);
  other.peer_report(place, false, "place failed (injected fault)", t0);
  EXPECT_EQ(other.plant().truth.player_mode(1), core::PlayerMode::Empty);
}

// A link cut past the participant lease loses the reports written meanwhile;
// the peer's latest status, transient-local, still comes and carries its
// latest end of action.
TEST_F(AgentLoopTest, AHandOffWhoseReportWasLostIsLearntFromThePeersStatus) {
  const core::Action place = place_on_tray();
  core::PlantState gripper_truth = core::PlantState::initial(cfg);
  gripper_truth.put(0, core::player_place(0, 0));
  wire::AgentActivity activity;
  activity.last_report = wire::to_wire(place, core::ActionReport{place.id, place.agent, true, ""});
  const wire::AgentStatus status = wire::status_of(place.agent, gripper_truth, activity);

  AgentLoop player = make(core::player(0));
  player.peer_command(place, t0);  // heard begin, before the cut
  player.peer_status(status, t0 + milliseconds(500));
  EXPECT_EQ(player.plant().truth.player_disc(0), 0);
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Tray);
  // Its report, resent after all, is not applied twice.
  player.peer_report(place, true, "", t0 + milliseconds(600));
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Tray);

  // A process started since never heard the place begin: an old end in a
  // peer's status is not replayed onto its own record.
  AgentLoop restarted = make(core::player(0));
  restarted.peer_status(status, t0);
  EXPECT_EQ(restarted.plant().truth.player_mode(0), core::PlayerMode::Empty);
}

// A peer cut off past the participant lease acted meanwhile on commands this
// process never heard (the player ejected a disc onto its tray): neither the
// report nor its begin came. Heard again after a silence, the peer's part is
// learnt again from its status, as at a start; a status heard without such a
// silence never overrides the mirror.
TEST_F(AgentLoopTest, APeerHeardAgainAfterASilenceIsLearntAgainFromItsStatus) {
  const core::AgentId player = core::player(0);
  const wire::AgentStatus empty = wire::status_of(player, core::PlantState::initial(cfg), wire::AgentActivity{});
  core::PlantState ejected = core::PlantState::initial(cfg);
  ejected.put(1, core::player_place(0, 0));  // disc 1: from column 1, not the gripper's own
  const wire::AgentStatus on_tray = wire::status_of(player, ejected, wire::AgentActivity{});

  AgentLoop gripper = make(core::linear_element(0));
  gripper.peer_status(empty, t0);
  gripper.peer_status(on_tray, t0 + milliseconds(200));
  EXPECT_EQ(gripper.plant().truth.player_disc(0), core::kNoDisc) << "not a start: the mirror holds";

  gripper.peer_status(empty, t0 + milliseconds(400));
  gripper.peer_status(on_tray, t0 + milliseconds(400) + std::chrono::seconds(6));
  EXPECT_EQ(gripper.plant().truth.player_disc(0), 1) << "heard again after 6 s: learnt again";
  const auto log = gripper.take().log;
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) {
    return l.find("player/0 again after 6000 ms") != std::string::npos;
  })) << (log.empty() ? "no line" : log.front());
}

// An idle peer heard again holds no interlock, though the report that would
// have ended it was lost in the silence.
TEST_F(AgentLoopTest, AnIdlePeerHeardAgainAfterASilenceHoldsNoInterlock) {
  AgentLoop gripper = make(core::linear_element(0));
  const wire::AgentStatus idle =
      wire::status_of(core::carousel(), core::PlantState::initial(cfg), wire::AgentActivity{});
  gripper.peer_status(idle, t0);
  gripper.peer_command(rotate(72.0), t0 + milliseconds(100));
  EXPECT_TRUE(gripper.plant().carousel_rotating);
  gripper.peer_status(idle, t0 + std::chrono::seconds(7));
  EXPECT_FALSE(gripper.plant().carousel_rotating);
}

// A 30 s cut between the boards: the gripper placed a disc on the player's
// tray as the cut began, the player heard neither the place nor its report.
// The gripper's status lists its latest hand-off at each peer's place: the
// player learns it from there, unless the player has done something newer
// at its tray since.
TEST_F(AgentLoopTest, APlayerLearnsAHandOffAtItsTrayFromTheGrippersStatus) {
  const core::Action place = place_on_tray();
  core::PlantState after_place = core::PlantState::initial(cfg);
  after_place.put(0, core::player_place(0, 0));
  wire::AgentActivity gripper;
  gripper.handoffs = {wire::to_wire(place, core::ActionReport{place.id, place.agent, true, ""})};
  const wire::AgentStatus status = wire::status_of(place.agent, after_place, gripper);

  AgentLoop player = make(core::player(0));
  player.peer_status(status, t0);
  EXPECT_EQ(player.plant().truth.player_disc(0), 0);
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Tray);
  EXPECT_EQ(player.activity().place_actions, std::vector<core::ActionId>{place.id});

  // It loads the disc; a gripper status still listing an older pick from the
  // tray (one it heard, then forgot) changes nothing.
  const core::Action load = act(ActionKind::Load, core::player(0));
  player.command(load, t0);
  player.tick(*player.next_wake());
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Loaded);
  core::Action old_pick = place;
  old_pick.id = place.id - 50;
  old_pick.kind = ActionKind::Pick;
  gripper.handoffs = {wire::to_wire(old_pick, core::ActionReport{old_pick.id, place.agent, true, ""})};
  player.peer_status(wire::status_of(place.agent, after_place, gripper), t0 + milliseconds(100));
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Loaded);
}

// A 3 s cut, within the lease: the reports come after all, but later than
// the gripper's status. The player learnt the place of the new disc from the
// status; the late report of the pick that took the old disc off its tray
// before must not take the new one off.
TEST_F(AgentLoopTest, ALateReportOfAnOlderHandOffDoesNotUndoOneLearnt) {
  core::Action earlier = place_on_tray();  // disc 1, heard
  earlier.disc = 1;
  core::Action pick = place_on_tray();
  pick.kind = ActionKind::Pick;
  pick.disc = 1;
  core::Action from_shelf = act(ActionKind::Pick, core::linear_element(0));  // disc 0, for the place
  from_shelf.place = core::shelf_place(0, 0);
  from_shelf.level = 0;
  from_shelf.disc = 0;
  core::Action place = place_on_tray();  // disc 0, planned after the picks
  core::PlantState after = core::PlantState::initial(cfg);
  after.put(0, core::player_place(0, 0));
  wire::AgentActivity gripper;
  gripper.handoffs = {wire::to_wire(place, core::ActionReport{place.id, place.agent, true, ""})};

  AgentLoop player = make(core::player(0));
  player.peer_report(earlier, true, "", t0);
  player.peer_status(wire::status_of(place.agent, after, gripper), t0 + milliseconds(100));
  player.peer_report(pick, true, "", t0 + milliseconds(200));
  EXPECT_EQ(player.plant().truth.player_disc(0), 0) << "the place learnt stands";
  EXPECT_EQ(player.plant().truth.player_mode(0), core::PlayerMode::Tray);
  player.peer_report(from_shelf, true, "", t0 + milliseconds(250));
  EXPECT_EQ(player.plant().truth.player_disc(0), 0) << "the pick of that disc from its shelf, before, does not take it";
  player.peer_report(place, true, "", t0 + milliseconds(300));  // and its own report changes nothing
  EXPECT_EQ(player.plant().truth.player_disc(0), 0);
}

// The other side of the same cut: the gripper joined again and adopts the
// player's part from its status, which does not know of the gripper's place.
// The gripper's own hand-off is newer than the latest action the player's
// status names at its tray, so it stays; a status that knows a newer one
// (the player loaded the disc) is taken as it is.
TEST_F(AgentLoopTest, AGrippersOwnHandOffIsKeptOverAPeersStatusThatMissedIt) {
  AgentLoop gripper = make(core::linear_element(0));
  gripper.plant().truth.put(0, core::gripper_place(0));
  gripper.plant().truth.set_gripper_level(0, cfg.player_level(0));
  const core::Action place = place_on_tray();
  gripper.command(place, t0);
  gripper.tick(*gripper.next_wake());
  ASSERT_EQ(reports(gripper.take()), std::vector<std::string>{std::to_string(place.id) + " ok"});
  ASSERT_EQ(gripper.activity().handoffs.size(), 1u);

  wire::AgentActivity player;
  player.place_actions = {place.id - 10};  // its eject before the place
  const wire::AgentStatus missed = wire::status_of(core::player(0), core::PlantState::initial(cfg), player);
  gripper.forget_peers();
  gripper.peer_status(missed, t0 + milliseconds(100));
  EXPECT_EQ(gripper.plant().truth.player_disc(0), 0) << "our place stays";
  EXPECT_EQ(gripper.plant().truth.player_mode(0), core::PlayerMode::Tray);

  core::PlantState loaded = core::PlantState::initial(cfg);
  const core::Action load = act(ActionKind::Load, core::player(0));
  loaded.mirror(place);
  loaded.mirror(load);
  player.place_actions = {load.id};
  gripper.forget_peers();
  gripper.peer_status(wire::status_of(core::player(0), loaded, player), t0 + milliseconds(200));
  EXPECT_EQ(gripper.plant().truth.player_mode(0), core::PlayerMode::Loaded);
}

TEST_F(AgentLoopTest, TheCarouselRefusesToRotateWhileAGripperIsEngaged) {
  AgentLoop carousel = make(core::carousel());
  const core::Action pick = pick_at_port(2, 0);
  carousel.peer_command(pick, t0);  // heard on the gripper's command partition
  EXPECT_TRUE(carousel.plant().engaged_with_carousel[2]);

  // No cause: the refusal is the device's own, reported at once.
  const core::Action bare = rotate(72.0);
  carousel.command(bare, t0);
  EXPECT_EQ(reports(carousel.take()),
            std::vector<std::string>{std::to_string(bare.id) +
                                     " refused: rotate: gripper of column 2 is engaged with the carousel"});

  // With the pick as its cause, the same rotation waits for the pick's end.
  core::Action after = rotate(72.0);
  after.causes = {pick.id};
  carousel.command(after, t0);
  EXPECT_TRUE(reports(carousel.take()).empty());
  carousel.peer_report(pick, true, "", t0 + milliseconds(30));
  EXPECT_FALSE(carousel.plant().engaged_with_carousel[2]);
  EXPECT_EQ(carousel.current_action(), after.id);
}

TEST_F(AgentLoopTest, APeersCommandHeardAfterItsReportHoldsNoInterlock) {
  AgentLoop carousel = make(core::carousel());
  const core::Action pick = pick_at_port(2, 0);
  carousel.peer_report(pick, true, "", t0);
  carousel.peer_command(pick, t0);  // late, on the manager's writer
  EXPECT_FALSE(carousel.plant().engaged_with_carousel[2]);
}

TEST_F(AgentLoopTest, AGripperWaitsForTheRotationItsPlaceAtThePortNeeds) {
  AgentLoop gripper = make(core::linear_element(1));
  core::Action r = rotate(cfg.column_angle_deg(1) - cfg.slot_angle_deg(3));
  gripper.peer_command(r, t0);  // the carousel turns
  core::Action pick = pick_at_port(1, 3);
  pick.disc = core::kNoDisc;
  pick.causes = {r.id};
  gripper.command(pick, t0);
  EXPECT_TRUE(reports(gripper.take()).empty()) << "held while the carousel turns";
  gripper.peer_report(r, true, "", t0 + milliseconds(10));
  // The gripper is at level 0, not at the port: the device's refusal, now
  // with every cause heard, is reported at once.
  const auto out = reports(gripper.take());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].find("gripper at level 0"), std::string::npos) << out[0];
  EXPECT_EQ(out[0].find("cause"), std::string::npos) << out[0];
}

TEST_F(AgentLoopTest, AHoldPastItsBoundIsRefusedNamingTheMissingCause) {
  AgentLoop player = make(core::player(0));
  core::Action load = act(ActionKind::Load, core::player(0));
  load.causes = {7, 9};
  player.command(load, t0);
  core::Action elsewhere = place_on_tray();  // cause 9: a place on player 1's tray
  elsewhere.id = 9;
  elsewhere.place = core::player_place(0, 1);
  player.peer_report(elsewhere, true, "", t0 + milliseconds(5));
  player.tick(t0 + kWait - milliseconds(1));
  EXPECT_TRUE(reports(player.take()).empty());
  player.tick(t0 + kWait);
  EXPECT_EQ(reports(player.take()),
            std::vector<std::string>{std::to_string(load.id) +
                                     " refused: load: no disc on the tray (waited 1500 ms for the report of cause 7, "
                                     "not heard)"});
  EXPECT_EQ(player.waiting(), 0u);
  EXPECT_FALSE(player.next_wake());
}

TEST_F(AgentLoopTest, ACauseHeardFailedRefusesAtOnce) {
  AgentLoop player = make(core::player(0));
  const core::Action place = place_on_tray();
  player.peer_report(place, false, "place failed (injected fault)", t0);
  core::Action load = act(ActionKind::Load, core::player(0));
  load.causes = {place.id};
  player.command(load, t0 + milliseconds(1));
  EXPECT_EQ(reports(player.take()),
            std::vector<std::string>{std::to_string(load.id) + " refused: cause " + std::to_string(place.id) +
                                     " failed: place failed (injected fault)"});
}

TEST_F(AgentLoopTest, ACauseInThePastHoldsNothing) {
  // A gripper that started after the rotation: it never heard the report,
  // but the carousel's status showed slot 3 aligned with column 1, holding
  // disc 5.
  AgentLoop gripper = make(core::linear_element(1));
  core::Action to_port = act(ActionKind::Move, core::linear_element(1));
  to_port.level = cfg.column.carousel_level;
  gripper.command(to_port, t0);
  gripper.tick(*gripper.next_wake());
  ASSERT_EQ(reports(gripper.take()), std::vector<std::string>{std::to_string(to_port.id) + " ok"});

  const core::Action r = rotate(cfg.column_angle_deg(1) - cfg.slot_angle_deg(3));
  core::Action into_slot = act(ActionKind::Place, core::linear_element(2));
  into_slot.place = core::slot_place(3);
  into_slot.disc = 5;
  core::PlantState seen = core::PlantState::initial(cfg);
  seen.mirror(r);
  seen.mirror(into_slot);
  gripper.peer_status(wire::status_of(core::carousel(), seen, {}), t0);

  core::Action pick = pick_at_port(1, 3);
  pick.disc = 5;
  pick.causes = {r.id};
  gripper.command(pick, t0);
  EXPECT_EQ(gripper.current_action(), pick.id) << "its effect is in the mirror: the cause is satisfied";
}

TEST_F(AgentLoopTest, AJammedDeviceRefusesWithoutHolding) {
  AgentLoop player = make(core::player(0));
  player.arm(Fault::Jam);
  core::Action load = act(ActionKind::Load, core::player(0));
  load.causes = {3};
  player.command(load, t0);
  EXPECT_EQ(reports(player.take()), std::vector<std::string>{std::to_string(load.id) + " refused: jammed"});
  EXPECT_EQ(player.activity().state, wire::AgentState::Jammed);
}

TEST_F(AgentLoopTest, AnActionEndsAtItsScaledDuration) {
  AgentLoop gripper = make(core::linear_element(0));
  core::Action move = act(ActionKind::Move, core::linear_element(0));
  move.level = 50;
  gripper.command(move, t0);
  EXPECT_EQ(gripper.activity().state, wire::AgentState::Busy);
  const auto ends = gripper.next_wake();
  ASSERT_TRUE(ends);
  const auto expected =
      std::chrono::duration<double, std::micro>(static_cast<double>(gripper.plant().timing.move(0, 50)) / 50.0);
  EXPECT_EQ(*ends - t0, std::chrono::duration_cast<Clock::duration>(expected));
  gripper.tick(*ends - milliseconds(1));
  EXPECT_TRUE(reports(gripper.take()).empty());
  gripper.tick(*ends);
  EXPECT_EQ(reports(gripper.take()), std::vector<std::string>{std::to_string(move.id) + " ok"});
  EXPECT_EQ(gripper.plant().truth.gripper_level(0), 50);
  EXPECT_EQ(gripper.activity().actions_done, 1u);
}

// A command received again (a recorded copy written on the bus again, a
// resend) is not run again, whether it still waits, runs or has ended, and
// nothing new is reported for it: the earlier report stands.
TEST_F(AgentLoopTest, AReplayedCommandRunsOnce) {
  AgentLoop gripper = make(core::linear_element(0));
  core::Action move = act(ActionKind::Move, core::linear_element(0));
  move.level = 50;
  gripper.command(move, t0);
  gripper.command(move, t0 + milliseconds(1));
  Outbox running = gripper.take();
  EXPECT_EQ(gripper.waiting(), 0u) << "the copy waits for nothing";
  ASSERT_EQ(running.log.size(), 1u);
  EXPECT_EQ(running.log[0], "command " + std::to_string(move.id) + " replayed: ignored (running)");
  gripper.tick(*gripper.next_wake());
  EXPECT_EQ(reports(gripper.take()), std::vector<std::string>{std::to_string(move.id) + " ok"});

  // Ended: the copy moves nothing back and reports nothing.
  core::Action back = act(ActionKind::Move, core::linear_element(0));
  back.level = 10;
  gripper.command(back, t0 + milliseconds(2));
  gripper.tick(*gripper.next_wake());
  ASSERT_EQ(reports(gripper.take()), std::vector<std::string>{std::to_string(back.id) + " ok"});
  gripper.command(move, t0 + milliseconds(3));
  const Outbox ended = gripper.take();
  EXPECT_TRUE(ended.reports.empty());
  EXPECT_EQ(ended.log, std::vector<std::string>{"command " + std::to_string(move.id) +
                                                " replayed: ignored (already ended: its report stands)"});
  EXPECT_EQ(gripper.current_action(), 0u);
  EXPECT_EQ(gripper.plant().truth.gripper_level(0), 10) << "the replayed move did not run";
  EXPECT_EQ(gripper.activity().actions_done, 2u);
  EXPECT_EQ(gripper.activity().actions_failed, 0u);
}

TEST_F(AgentLoopTest, AReplayedCommandWaitingForItsCauseIsHeldOnce) {
  AgentLoop player = make(core::player(0));
  const core::Action place = place_on_tray();
  core::Action load = act(ActionKind::Load, core::player(0));
  load.causes = {place.id};
  player.command(load, t0);
  player.command(load, t0 + milliseconds(10));
  EXPECT_EQ(player.waiting(), 1u);
  EXPECT_EQ(player.take().log, std::vector<std::string>{"command " + std::to_string(load.id) +
                                                        " replayed: ignored (waiting for the device)"});
  player.peer_report(place, true, "", t0 + milliseconds(20));
  player.tick(*player.next_wake());
  EXPECT_EQ(reports(player.take()), std::vector<std::string>{std::to_string(load.id) + " ok"});
  EXPECT_FALSE(player.next_wake()) << "nothing else to run";
}

// A restarted agent knows from its record its latest end and its hand-offs:
// a replay of one of them is not run either; a new command is.
TEST_F(AgentLoopTest, AReplayAfterARestartOfWhatTheRecordSaysEndedIsNotRun) {
  const core::Action place = place_on_tray();
  wire::AgentActivity record;
  record.last_report = wire::to_wire(place, core::ActionReport{place.id, place.agent, true, ""});
  record.handoffs = {record.last_report};
  core::Action earlier = act(ActionKind::Pick, core::linear_element(0));
  earlier.place = core::player_place(0, 1);
  earlier.level = cfg.player_level(1);
  record.handoffs.insert(record.handoffs.begin(),
                         wire::to_wire(earlier, core::ActionReport{earlier.id, earlier.agent, true, ""}));
  AgentLoop gripper = make(core::linear_element(0));
  gripper.resume(record);
  gripper.command(place, t0);
  gripper.command(earlier, t0);
  const Outbox replays = gripper.take();
  EXPECT_TRUE(replays.reports.empty()) << "neither run nor refused";
  EXPECT_EQ(replays.log.size(), 2u);
  EXPECT_EQ(gripper.current_action(), 0u);
  EXPECT_EQ(gripper.waiting(), 0u);

  core::Action move = act(ActionKind::Move, core::linear_element(0));
  move.level = 30;
  gripper.command(move, t0);
  EXPECT_EQ(gripper.current_action(), move.id) << "a new action id runs";
}

// A malformed command is refused once, however often it comes.
TEST_F(AgentLoopTest, AReplayedMalformedCommandIsRefusedOnce) {
  AgentLoop gripper = make(core::linear_element(0));
  wire::Command c;
  c.action_id(4242);
  gripper.malformed(c, "unknown action kind");
  gripper.malformed(c, "unknown action kind");
  const Outbox out = gripper.take();
  EXPECT_EQ(reports(out), std::vector<std::string>{"4242 refused: unknown action kind"});
  EXPECT_EQ(gripper.activity().actions_failed, 1u);
}

// A cause is waited for only if its report can reach the agent: each agent
// reads the reports of every peer whose ends its device's checks depend on.
TEST(CauseReaders, EveryAgentReadsThePeersWhoseEndsItWaitsFor) {
  const core::PlantConfig cfg;
  const auto reads = [&](core::AgentId reader, core::AgentId peer) {
    const auto peers = wire::peer_partitions(reader, cfg);
    return std::find(peers.begin(), peers.end(), wire::partition_of(peer).front()) != peers.end();
  };
  for (int c = 0; c < cfg.columns; ++c) {
    const auto gripper = core::linear_element(c);
    EXPECT_TRUE(reads(gripper, core::carousel())) << "the rotation a pick or place at the port waits for";
    for (int o = 0; o < cfg.columns; ++o) {
      if (o != c) {
        EXPECT_TRUE(reads(gripper, core::linear_element(o))) << "a disc another gripper put in a slot";
      }
    }
    EXPECT_TRUE(reads(core::carousel(), gripper)) << "the pick or place at the port a rotation waits for";
  }
  for (int p = 0; p < cfg.players(); ++p) {
    const auto gripper = core::linear_element(cfg.column_of_player(p));
    EXPECT_TRUE(reads(core::player(p), gripper)) << "the place on the tray a load waits for";
    EXPECT_TRUE(reads(gripper, core::player(p))) << "the eject a pick from the tray waits for";
  }
}

}  // namespace
}  // namespace mhm::agents
