#pragma once
// The user's side of the manager over DDS, shared by mhmctl, mhm_loadgen and
// the integration tests: one request in, its reply out (matched by client
// name and sequence number), request statuses as they change, and the
// latest plant snapshot. Listener callbacks only store and notify.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "mhm/manager_dds/protocol.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/qos.hpp"

namespace mhm::clients {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

wire::UserRequest play_request(const std::string& user, int post, int disc);
wire::UserRequest stop_request(const std::string& user);
wire::UserRequest cancel_request(std::uint64_t request_id);
wire::UserRequest priority_request(const std::string& user, double factor);
wire::UserRequest service_request(const std::string& agent, bool in_service);
// The manager compares its disc database with the agents' statuses and
// repairs it from them; the reply's text lists the differences.
wire::UserRequest audit_request();
// A browsing hint (mhm/hint): `user` at `post` looks at disc `disc`'s page now.
wire::Hint hint_of(const std::string& user, int post, int disc);

// No answer in time: the manager is not running, not on this domain, or busy.
struct NoAnswer {
  std::string what;
};

class ManagerClient {
 public:
  // Requests go in the partition of `role` (manager_dds/protocol.hpp); the
  // manager refuses the kinds the role may not ask for.
  static std::variant<std::unique_ptr<ManagerClient>, wire::NodeError> create(
      const wire::NodeOptions& options, manager_dds::Role role = manager_dds::Role::Operator);
  ~ManagerClient();

  // Sends one request and waits for its reply. Waits first (within the same
  // deadline) for the manager's request reader and reply writer to match,
  // so the reply of a volatile topic cannot be missed. Unanswered, the same
  // request is sent again each second until the timeout (a manager that
  // restarted meanwhile never had it), and answered once.
  std::variant<wire::UserReply, NoAnswer> call(wire::UserRequest request, Clock::duration timeout);
  // Sends one hint and waits for the manager's answer (accepted, or refused with the reason).
  std::variant<wire::UserReply, NoAnswer> call(wire::Hint hint, Clock::duration timeout);

  // The newest snapshot, waiting for one if none came yet.
  std::optional<wire::PlantSnapshot> snapshot(Clock::duration timeout);

  // The latest status of a request, once `done(status)` holds or the deadline passes.
  std::optional<wire::RequestStatus> wait_status(std::uint64_t id,
                                                 const std::function<bool(const wire::RequestStatus&)>& done,
                                                 Clock::time_point deadline);
  std::optional<wire::RequestStatus> status(std::uint64_t id);
  // Drops the status of a request the caller is done with. Every status
  // heard is kept for status() and wait_status(); a client that runs for
  // days (mhm_loadgen) forgets the ended ones so it holds the requests in
  // flight, not every request of the run.
  void forget(std::uint64_t id);
  // Called (on a DDS thread) for every request status received.
  void on_status(std::function<void(const wire::RequestStatus&)> callback);

  const std::string& name() const { return name_; }

 private:
  class Listener;
  ManagerClient(std::unique_ptr<wire::Node> node, manager_dds::Role role);
  template <class T>
  bool wait_matched(const wire::Writer<T>& writer, Clock::time_point deadline);
  template <class T>
  std::variant<wire::UserReply, NoAnswer> send_and_wait(wire::Writer<T>& writer, T sample, Clock::duration timeout);

  std::string name_;
  std::uint64_t next_seq_{1};
  std::unique_ptr<wire::Node> node_;
  std::unique_ptr<Listener> listener_;
  wire::Writer<wire::UserRequest> requests_;
  wire::Writer<wire::Hint> hints_;
  wire::Reader<wire::UserReply> replies_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::uint64_t, wire::UserReply> reply_by_seq_;
  std::map<std::uint64_t, wire::RequestStatus> status_by_id_;
  std::optional<wire::PlantSnapshot> snapshot_;
  std::function<void(const wire::RequestStatus&)> status_callback_;
};

}  // namespace mhm::clients
