// The reconciler on its own: an audit lists what the agents have elsewhere,
// and a repair adopts it.

#include <gtest/gtest.h>

#include "mhm/core/reconciler.hpp"

namespace mhm::core {
namespace {

struct Log : ManagerOutputs {
  void send(const Action&) override {}
  void publish(const RequestStatus&) override {}
  void disc_moved(DiscId d, const Place&) override { moved.push_back(d); }
  std::vector<DiscId> moved;
};

struct ReconcilerTest : ::testing::Test {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  PlantState current = PlantState::initial(cfg);
  Plan plan{current};
  FaultPolicy faults{cfg.discs};
  Log out;
  Reconciler reconciler{current, plan, faults, out};
  PlantState truth = current;
  const Place shelf = current.where(0);
};

TEST_F(ReconcilerTest, AnAuditWithoutRepairOnlyLists) {
  truth.put(0, gripper_place(shelf.column));
  truth.put(1, Place{});
  const AuditReport report = reconciler.audit(truth, false, 0);
  ASSERT_EQ(report.differences.size(), 2u);
  EXPECT_EQ(report.differences[0].kind, AuditDifference::Kind::Moved);
  EXPECT_EQ(report.differences[1].kind, AuditDifference::Kind::Missing);
  EXPECT_FALSE(report.repaired);
  EXPECT_EQ(current.where(0), shelf);
  EXPECT_TRUE(out.moved.empty());
  EXPECT_NE(report.text().find("2 difference(s)"), std::string::npos);
}

TEST_F(ReconcilerTest, ARepairAdoptsTheAgentsTruth) {
  truth.put(0, gripper_place(shelf.column));
  truth.put(1, Place{});
  const AuditReport report = reconciler.audit(truth, true, 0);
  EXPECT_TRUE(report.repaired);
  EXPECT_EQ(current.where(0), gripper_place(shelf.column));
  EXPECT_EQ(plan.predicted().where(0), gripper_place(shelf.column));  // computed again
  EXPECT_TRUE(faults.uncertain(1));
  EXPECT_EQ(reconciler.audit(truth, false, 0).differences.size(), 1u);  // disc 1 stays missing
}

TEST_F(ReconcilerTest, ARestartAdoptsTheTruthWholesale) {
  truth.put(2, Place{});
  reconciler.adopt(truth, 0);
  EXPECT_EQ(current, truth);
  EXPECT_TRUE(faults.uncertain(2));
  EXPECT_EQ(out.moved, (std::vector<DiscId>{2}));
}

}  // namespace
}  // namespace mhm::core
