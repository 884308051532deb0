#include "mhm/clients/manager_client.hpp"

#include <unistd.h>

#include <random>
#include <stdexcept>
#include <thread>

#include "mhm/manager_dds/protocol.hpp"
#include "mhm/wire/topics.hpp"

namespace mhm::clients {

using eprosima::fastrtps::types::ReturnCode_t;
using manager_dds::RequestKind;

namespace {

wire::UserRequest request_of(RequestKind kind) {
  wire::UserRequest r;
  r.kind(static_cast<std::uint8_t>(kind));
  r.post(-1);
  r.disc(-1);
  r.factor(1.0);
  r.in_service(true);
  return r;
}

// Unique across hosts and restarts: host, pid and a random tag.
std::string unique_client_name() {
  char host[64] = {};
  gethostname(host, sizeof host - 1);
  std::random_device rd;
  return std::string(host).substr(0, 32) + "/" + std::to_string(getpid()) + "/" + std::to_string(rd() % 100000);
}

}  // namespace

wire::UserRequest play_request(const std::string& user, int post, int disc) {
  auto r = request_of(RequestKind::Play);
  r.user(user);
  r.post(post);
  r.disc(disc);
  return r;
}

wire::UserRequest stop_request(const std::string& user) {
  auto r = request_of(RequestKind::Stop);
  r.user(user);
  return r;
}

wire::UserRequest cancel_request(std::uint64_t request_id) {
  auto r = request_of(RequestKind::Cancel);
  r.request_id(request_id);
  return r;
}

wire::UserRequest priority_request(const std::string& user, double factor) {
  auto r = request_of(RequestKind::Priority);
  r.user(user);
  r.factor(factor);
  return r;
}

wire::UserRequest service_request(const std::string& agent, bool in_service) {
  auto r = request_of(RequestKind::Service);
  r.agent(agent);
  r.in_service(in_service);
  return r;
}

wire::UserRequest audit_request() { return request_of(RequestKind::Audit); }

wire::Hint hint_of(const std::string& user, int post, int disc) {
  wire::Hint h;
  h.user(user);
  h.post(post);
  h.disc(disc);
  h.time_us(std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count());
  return h;
}

// Stores what arrives and wakes the waiters; nothing else on DDS threads.
class ManagerClient::Listener final : public dds::DataReaderListener {
 public:
  explicit Listener(ManagerClient& c) : client_(c) {}
  void on_data_available(dds::DataReader* reader) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    if (topic == wire::topics::kUserReply) {
      store_replies(reader);
    } else if (topic == wire::topics::kRequestStatus) {
      store_statuses(reader);
    } else {
      store_snapshot(reader);
    }
    client_.changed_.notify_all();
  }

 private:
  void store_replies(dds::DataReader* reader) {
    for (auto& r : wire::Reader<wire::UserReply>(reader).take()) {
      if (r.client().to_string() != client_.name_) continue;
      std::lock_guard lock(client_.mutex_);
      client_.reply_by_seq_[r.seq()] = r;
    }
  }
  void store_statuses(dds::DataReader* reader) {
    for (auto& s : wire::Reader<wire::RequestStatus>(reader).take()) {
      std::function<void(const wire::RequestStatus&)> callback;
      {
        std::lock_guard lock(client_.mutex_);
        client_.status_by_id_[s.id()] = s;
        callback = client_.status_callback_;
      }
      if (callback) callback(s);
    }
  }
  void store_snapshot(dds::DataReader* reader) {
    auto taken = wire::Reader<wire::PlantSnapshot>(reader).take();
    if (taken.empty()) return;
    std::lock_guard lock(client_.mutex_);
    client_.snapshot_ = std::move(taken.back());
  }
  ManagerClient& client_;
};

std::variant<std::unique_ptr<ManagerClient>, wire::NodeError> ManagerClient::create(const wire::NodeOptions& options,
                                                                                    manager_dds::Role role) {
  auto made = wire::Node::create(options);
  if (auto* err = std::get_if<wire::NodeError>(&made)) return *err;
  try {
    return std::unique_ptr<ManagerClient>(
        new ManagerClient(std::get<std::unique_ptr<wire::Node>>(std::move(made)), role));
  } catch (const std::logic_error& e) {
    // Under DDS Security: an identity whose permissions do not let it write
    // in the role's partition (a kiosk's certificate asking as an operator).
    return wire::NodeError{std::string(e.what()) + " (role " + manager_dds::to_string(role) + ")"};
  }
}

ManagerClient::ManagerClient(std::unique_ptr<wire::Node> node, manager_dds::Role role)
    : name_(unique_client_name()), node_(std::move(node)), listener_(std::make_unique<Listener>(*this)) {
  const wire::QosLimits limits;
  requests_ = node_->writer<wire::UserRequest>(wire::topics::kUserRequest, wire::qos::stream_writer(), nullptr,
                                               manager_dds::request_partition(role));
  hints_ = node_->writer<wire::Hint>(wire::topics::kHint, wire::qos::stream_writer());
  replies_ =
      node_->reader<wire::UserReply>(wire::topics::kUserReply, wire::qos::user_reply_reader(limits), listener_.get());
  node_->reader<wire::RequestStatus>(wire::topics::kRequestStatus, wire::qos::request_status_reader(limits),
                                     listener_.get());
  node_->reader<wire::PlantSnapshot>(wire::topics::kPlantState, wire::qos::snapshot_reader(), listener_.get());
}

// The Node deletes the readers before the listener goes.
ManagerClient::~ManagerClient() { node_.reset(); }

template <class T>
bool ManagerClient::wait_matched(const wire::Writer<T>& writer, Clock::time_point deadline) {
  for (;;) {
    dds::PublicationMatchedStatus pub;
    dds::SubscriptionMatchedStatus sub;
    writer.raw()->get_publication_matched_status(pub);
    replies_.raw()->get_subscription_matched_status(sub);
    if (pub.current_count > 0 && sub.current_count > 0) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Requests and hints share the client's sequence and the reply topic.
// Unanswered, the same sample (client and sequence number) is sent again
// every kResend until the deadline: a manager restarted meanwhile is a new
// participant whose reader never had the first (a volatile sample), and a
// reply may be lost with the manager that was writing it. The manager
// answers a repeat as it answered the first (manager_dds::ReplyBook), so a
// request is served once however often it is sent.
template <class T>
std::variant<wire::UserReply, NoAnswer> ManagerClient::send_and_wait(wire::Writer<T>& writer, T sample,
                                                                     Clock::duration timeout) {
  constexpr auto kResend = std::chrono::seconds(1);
  const auto deadline = Clock::now() + timeout;
  if (!wait_matched(writer, deadline))
    return NoAnswer{"no manager found on domain " + std::to_string(node_->options().domain)};
  const std::uint64_t seq = next_seq_++;
  sample.client(name_);
  sample.seq(seq);
  bool sent = false;
  std::unique_lock lock(mutex_);
  const auto answered = [&] { return reply_by_seq_.count(seq) > 0; };
  while (!answered()) {
    if (Clock::now() >= deadline)
      return NoAnswer{sent ? "the manager did not answer in time" : "the request could not be sent"};
    lock.unlock();
    sent = writer.write(sample) || sent;
    lock.lock();
    changed_.wait_until(lock, std::min(deadline, Clock::now() + kResend), answered);
  }
  auto reply = reply_by_seq_.at(seq);
  reply_by_seq_.erase(seq);
  return reply;
}

std::variant<wire::UserReply, NoAnswer> ManagerClient::call(wire::UserRequest request, Clock::duration timeout) {
  return send_and_wait(requests_, std::move(request), timeout);
}

std::variant<wire::UserReply, NoAnswer> ManagerClient::call(wire::Hint hint, Clock::duration timeout) {
  return send_and_wait(hints_, std::move(hint), timeout);
}

std::optional<wire::PlantSnapshot> ManagerClient::snapshot(Clock::duration timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return snapshot_.has_value(); });
  return snapshot_;
}

std::optional<wire::RequestStatus> ManagerClient::wait_status(
    std::uint64_t id, const std::function<bool(const wire::RequestStatus&)>& done, Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  changed_.wait_until(lock, deadline, [&] {
    const auto it = status_by_id_.find(id);
    return it != status_by_id_.end() && done(it->second);
  });
  const auto it = status_by_id_.find(id);
  if (it == status_by_id_.end()) return std::nullopt;
  return it->second;
}

std::optional<wire::RequestStatus> ManagerClient::status(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  const auto it = status_by_id_.find(id);
  if (it == status_by_id_.end()) return std::nullopt;
  return it->second;
}

void ManagerClient::forget(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  status_by_id_.erase(id);
}

void ManagerClient::on_status(std::function<void(const wire::RequestStatus&)> callback) {
  std::lock_guard lock(mutex_);
  status_callback_ = std::move(callback);
}

}  // namespace mhm::clients
