// The simulated device's record (--state-file): read back as written, its
// latest end of action with it, so a restarted agent still tells how it ended.
#include "mhm/agents/state_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "mhm/wire/agent_status.hpp"

namespace mhm::agents {
namespace {

struct TempFile {
  std::string path = "/tmp/mhm-state-test-" + std::to_string(::getpid()) + ".txt";
  ~TempFile() { std::remove(path.c_str()); }
};

TEST(StateFile, TheRecordAndItsLatestEndOfActionAreReadBackAsWritten) {
  const core::PlantConfig cfg;
  const core::AgentId gripper = core::linear_element(1);
  core::PlantState truth = core::PlantState::initial(cfg);
  truth.put(6, core::gripper_place(1));
  truth.set_gripper_level(1, 1);
  core::Action pick;
  pick.id = 4711;
  pick.agent = gripper;
  pick.kind = core::ActionKind::Pick;
  pick.level = 1;
  pick.place = core::shelf_place(1, 1);
  pick.disc = 6;
  pick.causes = {4700, 4702};
  wire::AgentActivity activity;
  activity.last_report = wire::to_wire(pick, core::ActionReport{pick.id, gripper, false, "pick: shelf jammed"});
  core::Action place = pick;
  place.id = 4690;
  place.kind = core::ActionKind::Place;
  place.place = core::player_place(1, 3);
  place.causes = {};
  activity.handoffs = {wire::to_wire(place, core::ActionReport{place.id, gripper, true, ""})};
  activity.place_actions = {4690, 0, 4711};
  const wire::AgentStatus saved = wire::status_of(gripper, truth, activity);
  TempFile f;
  ASSERT_TRUE(save_state(f.path, saved));

  core::PlantState read = core::PlantState::initial(cfg);
  wire::AgentActivity record;
  bool loaded = false;
  ASSERT_EQ(load_state(f.path, gripper, cfg, read, record, loaded), std::nullopt);
  EXPECT_TRUE(loaded);
  EXPECT_EQ(read.gripper(1), 6);
  EXPECT_EQ(record.last_report, saved.last_report());
  EXPECT_EQ(record.handoffs, saved.handoffs());
  EXPECT_EQ(record.place_actions, saved.place_actions());
  EXPECT_TRUE(same_record(saved, wire::status_of(gripper, read, record)));
}

// What load_state makes of a file holding `text`, as player 2's record.
struct Loaded {
  std::optional<std::string> why;
  wire::AgentActivity record;
  bool loaded{false};
};
Loaded load_text(const std::string& text) {
  const core::PlantConfig cfg;
  TempFile f;
  std::ofstream(f.path) << text;
  core::PlantState truth = core::PlantState::initial(cfg);
  Loaded l;
  l.why = load_state(f.path, core::player(2), cfg, truth, l.record, l.loaded);
  return l;
}

TEST(StateFile, ARecordWithoutAnEndOfActionIsStillRead) {
  const Loaded l = load_text("mhm-agent-state-1\n0 -1 0\n2 -1 0\n");
  EXPECT_EQ(l.why, std::nullopt) << "a player's record";
  EXPECT_TRUE(l.loaded);
  EXPECT_EQ(l.record.last_report.action().action_id(), 0u);
}

TEST(StateFile, ARecordWithoutHandOffsIsStillRead) {
  const Loaded l = load_text("mhm-agent-state-2\n0 -1 0\n2 -1 0\n17 2 2 1 0 4 0 2 0 -1 2 -1 0 0 1\n\n");
  EXPECT_EQ(l.why, std::nullopt);
  EXPECT_TRUE(l.loaded);
  EXPECT_EQ(l.record.last_report.action().action_id(), 17u);
  EXPECT_TRUE(l.record.handoffs.empty());
  EXPECT_TRUE(l.record.place_actions.empty());
}

TEST(StateFile, TruncatedHandOffsAreNamed) {
  const Loaded l = load_text("mhm-agent-state-3\n0 -1 0\n2 -1 0\n17 2 2 1 0 4 0 2 0 -1 2 -1 0 0 1\n\n1\n");
  ASSERT_TRUE(l.why.has_value());
  EXPECT_NE(l.why->find("hand-offs"), std::string::npos) << *l.why;
  EXPECT_FALSE(l.loaded);
}

TEST(StateFile, ATruncatedEndOfActionIsNamed) {
  const Loaded l = load_text("mhm-agent-state-2\n0 -1 0\n2 -1 0\n17 2\n");
  ASSERT_TRUE(l.why.has_value());
  EXPECT_NE(l.why->find("latest end of action"), std::string::npos) << *l.why;
  EXPECT_FALSE(l.loaded);
}

}  // namespace
}  // namespace mhm::agents
