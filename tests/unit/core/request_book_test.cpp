// The request book on its own: a play checked and queued as a macro action,
// followed through the plan to playing, withdrawn, planned again after a
// fault or failed, and its user, post and disc freed at its end.

#include <gtest/gtest.h>

#include "core_parts.hpp"

namespace mhm::core {
namespace {

struct RequestBookTest : ::testing::Test, mhm::testing::CoreParts {
  RequestId play(const std::string& user, PostId post, DiscId disc) {
    auto r = book.play(PlayRequest{user, post, disc}, 0);
    EXPECT_TRUE(std::holds_alternative<RequestId>(r)) << std::get<Rejection>(r).reason;
    return std::get<RequestId>(r);
  }
  RejectReason refusal(const PlayRequest& p) {
    auto r = book.play(p, 0);
    EXPECT_TRUE(std::holds_alternative<Rejection>(r));
    return std::holds_alternative<Rejection>(r) ? std::get<Rejection>(r).code : RejectReason::Malformed;
  }
};

TEST_F(RequestBookTest, APlayIsQueuedAsADeliveryInItsDiscsColumn) {
  const RequestId id = play("ann", 0, 5);
  ASSERT_NE(book.status(id), nullptr);
  EXPECT_EQ(book.status(id)->state, RequestState::Queued);
  EXPECT_EQ(out.statuses.back().id, id);
  const auto& list = planner.pending(current.where(5).column);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].kind, MacroKind::Deliver);
  EXPECT_EQ(list[0].request, id);
  EXPECT_GT(stats.weight(5, 0), 0.0);  // the statistic processor heard of it
}

TEST_F(RequestBookTest, APlayIsRefusedForWhatOtherRequestsHold) {
  play("ann", 0, 5);
  EXPECT_EQ(refusal({"ann", 1, 6}), RejectReason::UserListening);
  EXPECT_EQ(refusal({"bob", 0, 6}), RejectReason::PostBusy);
  EXPECT_EQ(refusal({"bob", 1, 5}), RejectReason::DiscBusy);
  EXPECT_EQ(refusal({"bob", 1, cfg.discs}), RejectReason::UnknownDisc);
  EXPECT_EQ(refusal({"bob", cfg.posts, 6}), RejectReason::UnknownPost);
  EXPECT_EQ(refusal({"", 1, 6}), RejectReason::Malformed);
  faults.set_uncertain(6, true);
  EXPECT_EQ(refusal({"bob", 1, 6}), RejectReason::DiscUnavailable);
}

TEST_F(RequestBookTest, ACancelBeforeCommitEndsItAndFreesUserPostAndDisc) {
  const RequestId id = play("ann", 0, 5);
  ASSERT_TRUE(std::holds_alternative<RequestId>(book.withdraw(id, RequestState::Cancelled, 0)));
  EXPECT_EQ(planner.size(), 0u);
  EXPECT_EQ(book.status(id)->state, RequestState::Cancelled);  // still answered once ended
  EXPECT_TRUE(book.open().empty());
  play("ann", 0, 5);  // everything it held is free again
}

TEST_F(RequestBookTest, ACommittedDeliveryIsAssignedExecutingThenPlaying) {
  const RequestId id = play("ann", 0, 5);
  const TaskId t = commit(5);
  EXPECT_EQ(book.status(id)->state, RequestState::Assigned);
  EXPECT_TRUE(book.brings_to_listener(5));
  book.executing(*plan.task(t), 0);
  EXPECT_EQ(book.status(id)->state, RequestState::Executing);
  Task done = *plan.task(t);
  book.reached_playing(done, from_seconds(30));
  EXPECT_EQ(book.status(id)->state, RequestState::Playing);
  ManagerSnapshot s;
  book.count(s);
  EXPECT_EQ(s.playing, 1);
  EXPECT_EQ(s.served, 1u);
  EXPECT_DOUBLE_EQ(s.wait_mean_s, 30.0);
}

TEST_F(RequestBookTest, ACancelOfAnUnsentDeliveryTakesThePlanBack) {
  const RequestId id = play("ann", 0, 5);
  commit(5);
  ASSERT_GT(plan.net().size(), 0u);
  book.withdraw(id, RequestState::Cancelled, 0);
  EXPECT_EQ(plan.net().size(), 0u);
  EXPECT_EQ(plan.predicted(), current);
}

TEST_F(RequestBookTest, AFaultPlansItAgainOnceThenFailsIt) {
  const RequestId id = play("ann", 0, 5);
  TaskId t = commit(5);
  Task task = *plan.task(t);
  plan.withdraw(t);  // as the fault response does first
  book.task_withdrawn(task, "gripper jammed", 0);
  EXPECT_EQ(book.status(id)->state, RequestState::Queued);
  EXPECT_NE(book.status(id)->reason.find("gripper jammed"), std::string::npos);
  t = commit(5);
  task = *plan.task(t);
  plan.withdraw(t);
  book.task_withdrawn(task, "gripper jammed again", 0);
  EXPECT_EQ(book.status(id)->state, RequestState::Failed);
}

TEST_F(RequestBookTest, AWaitingRequestForADiscBecomeUncertainFails) {
  const RequestId id = play("ann", 0, 5);
  faults.set_uncertain(5, true);
  book.fail_waiting_for_uncertain(0);
  EXPECT_EQ(book.status(id)->state, RequestState::Failed);
  EXPECT_EQ(planner.size(), 0u);
}

TEST_F(RequestBookTest, AQueuedRequestSaysWhichAgentItWaitsFor) {
  const RequestId id = play("ann", 0, 5);
  service.take_out(switching_matrix(), OutOfService::Operator, "maintenance");
  book.explain_waits(0);
  EXPECT_EQ(book.status(id)->reason, "waiting: the switching matrix is out of service");
  service.bring_in(switching_matrix(), OutOfService::Operator);
  book.explain_waits(0);
  EXPECT_EQ(book.status(id)->reason, "");
}

TEST_F(RequestBookTest, ARestartPlansAStoredRequestAgainFromItsShelf) {
  PersistedState stored;
  RequestStatus s;
  s.id = 7;
  s.user = "ann";
  s.post = 2;
  s.disc = 5;
  s.state = RequestState::Executing;
  stored.requests.push_back(s);
  stored.next_request = 3;
  book.restore(stored, 0);
  EXPECT_EQ(book.status(7)->state, RequestState::Queued);
  EXPECT_EQ(book.next_id(), 8u);
  EXPECT_EQ(planner.size(), 1u);
}

}  // namespace
}  // namespace mhm::core
