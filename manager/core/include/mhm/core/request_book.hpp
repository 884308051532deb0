#pragma once
// The request book: every request from its acceptance to its end (DESIGN.md
// section 4). It checks a play against the plant and the other requests,
// queues its delivery as a macro action, follows it through the plan
// (assigned, executing, playing), plans it again after a fault or ends it
// with the reason, and publishes every status change. It keeps which user,
// post and disc each open request holds, and the ended requests a client
// may still ask about.

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "mhm/core/agent_service.hpp"
#include "mhm/core/config.hpp"
#include "mhm/core/fault_policy.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/low_level_planner.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/core/plan.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/route.hpp"
#include "mhm/core/route_estimator.hpp"
#include "mhm/core/statistics.hpp"
#include "mhm/core/users.hpp"

namespace mhm::core {

class Homing;

// An open request: its status and where its work is.
struct RequestRecord {
  RequestStatus status;
  MacroId macro{0};       // while its macro action waits in a list
  TaskId task{0};         // while its actions are in the net
  bool withdrawn{false};  // cancelled or abandoned after its disc left the shelf: stopped on arrival
  int attempts{0};
};

class RequestBook {
 public:
  // Ended requests still answered by status().
  static constexpr std::size_t kFinalKept = 2048;

  // `homing` stops a disc that plays (a user's stop, a withdrawn delivery
  // arriving).
  RequestBook(const PlantConfig& cfg, ManagerOutputs& out, UserRegistry& users, RequestStatistics& stats,
              HighLevelPlanner& planner, Plan& plan, LowLevelPlanner& low_level, const RouteEstimator& routes,
              const FaultPolicy& faults, const AgentService& service, Homing& homing);

  // --- a user's calls
  Result<RequestId> play(const PlayRequest& r, TimeUs now);
  // Cancel (`as` Cancelled) and abandon (Abandoned): the request ends now; a
  // disc already on its way completes its delivery and is stopped at once,
  // so nothing is left half-done.
  Result<RequestId> withdraw(RequestId id, RequestState as, TimeUs now);
  Result<RequestId> stop(const UserId& user, TimeUs now);
  Result<double> set_priority(const UserId& user, double factor);

  // --- what the plan does with a delivery
  // Its macro action was committed as task `t` on route `r`.
  void assigned(const MacroAction& m, const Route& r, TaskId t, TimeUs now);
  // Its first action is being sent.
  void executing(const Task& task, TimeUs now);
  // Request `id`'s disc was fetched ahead from a hint: its delivery is task
  // `t` to player `p` (under way, or only play and connect left), and the
  // macro action it was queued with leaves its list.
  void ride(RequestId id, TaskId t, int p, TimeUs now);
  // Its disc plays to its post: the request is playing, or, withdrawn
  // meanwhile, stopped at once.
  void reached_playing(const Task& task, TimeUs now);
  // A fault withdrew the task (`task` as it was): its request goes back to a
  // list once, or fails with `why`.
  // `counts`: a fault of the request's own action (tried once more); an
  // agent leaving service, or an action before it failing, is not.
  void task_withdrawn(const Task& task, const std::string& why, TimeUs now, bool counts = true);
  // A request still waiting in a list for a disc nobody can now promise ends
  // with the reason instead of waiting for ever (an audit can find the disc).
  void fail_waiting_for_uncertain(TimeUs now);
  // Requests held by an agent out of service say so in their status.
  void explain_waits(TimeUs now);

  // --- a restart: the stored open requests carried on from where the
  // reconciled current state has their discs, or planned again.
  void restore(const PersistedState& stored, TimeUs now);

  // --- what the manager's recovery asks
  // Work that will bring disc `d` to its listener is in the plan, or it plays.
  bool brings_to_listener(DiscId d) const;
  // Post `q` is heard from player `p`, or a delivery to it is under way.
  bool keeps_post(PostId q, int p) const;

  // --- views
  const RequestStatus* status(RequestId id) const;  // open, or ended lately
  std::vector<RequestStatus> open() const;          // by id
  void count(ManagerSnapshot& s) const;             // queued, playing, served, ended, mean wait
  RequestId next_id() const { return next_request_; }

 private:
  using Records = std::map<RequestId, RequestRecord>;
  static Rejection reject(RejectReason code, std::string reason) { return Rejection{code, std::move(reason)}; }
  std::optional<Rejection> check(const PlayRequest& r, TimeUs now);
  RequestRecord& open_record(const RequestStatus& s);
  void publish(RequestRecord& r, RequestState s, std::string reason, TimeUs now);
  void user_touched(const UserId& u);
  void queue_deliver(RequestRecord& rec);
  void now_playing(RequestRecord& rec, std::string reason, TimeUs now);
  void release_post(PostId post, RequestId id);
  void finish_record(Records::iterator it);
  // Ends a request: publishes, frees its user and disc (its post stays taken
  // while a stop is still to disconnect it).
  void end_request(Records::iterator it, RequestState s, std::string reason, TimeUs now);
  bool carry_on_in_player(RequestRecord& rec, TimeUs now);

  const PlantConfig& cfg_;
  ManagerOutputs& out_;
  UserRegistry& users_;
  RequestStatistics& stats_;
  HighLevelPlanner& planner_;
  Plan& plan_;
  LowLevelPlanner& low_level_;
  const RouteEstimator& routes_;
  const FaultPolicy& faults_;
  const AgentService& service_;
  Homing& homing_;

  Records records_;
  std::deque<RequestStatus> finals_;
  std::unordered_map<UserId, RequestId> by_user_;
  std::vector<RequestId> by_disc_;
  std::vector<RequestId> by_post_;
  RequestId next_request_{1};
  std::uint64_t served_{0};
  std::uint64_t ended_{0};
  double wait_sum_s_{0};
};

}  // namespace mhm::core
