#pragma once
// One DDS participant with one publisher and one subscriber, and typed
// writer/reader helpers. Entities are created participant, type, topic,
// publisher, writer (after the Fast DDS 2.x examples); the destructor deletes
// everything it created. A process has one Node.

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "mhm/wire/auth_watch.hpp"
#include "mhm/wire/link_watch.hpp"
#include "mhm/wire/types.hpp"

namespace mhm::wire {

namespace dds = eprosima::fastdds::dds;

// udp: UDPv4 only (the default: works across hosts and containers, and a
// killed process leaves nothing in /dev/shm). shm: shared memory only (one
// host). builtin: Fast DDS's own choice (UDPv4 plus shared memory).
enum class Transport : std::uint8_t { Udp, Shm, Builtin };
const char* to_string(Transport t);
std::optional<Transport> parse_transport(const std::string& text);  // udp|shm|default

inline constexpr int kMaxDomain = 232;

// How long a participant may be silent before its peers drop it (node.cpp
// says why it is long); an agent stalled about this long joins again.
inline constexpr std::chrono::seconds kParticipantLease{10};
// How long a secured peer may stay discovered and not authenticated before
// this process joins again (AuthWatch). Fast DDS 2.9 resends a handshake
// message on a period doubling from 0.5 s: by 20 s it has resent five
// times, and the handshake is taken for lost, not slow.
inline constexpr std::chrono::seconds kAuthenticationBound{20};

// How long Node::close() waits in all for the writers' last samples to be
// acknowledged (a reader of a peer that stops with us never acknowledges).
inline constexpr std::chrono::milliseconds kLastSamplesWait{500};

struct NodeOptions {
  std::string name{"mhm"};  // participant name, for tools and logs
  int domain{0};            // 0 .. kMaxDomain
  Transport transport{Transport::Udp};
  // Unicast discovery (no multicast): IPv4 addresses or host names of the
  // other hosts; the own host's addresses are added by Node (node.cpp).
  std::vector<std::string> initial_peers;
  // ADDR:PORT of a Fast DDS Discovery Server (fast-discovery-server -i 0):
  // the participant is its CLIENT and uses no multicast. Empty: none.
  std::string discovery_server;
  // DDS Security (PKI-DH, Access-Permissions, AES-GCM-GMAC) from a
  // directory of launch/make-pki.sh: ca.pem, governance.p7s and
  // <identity>/{cert.pem,key.pem,permissions.p7s}. Empty: no security.
  std::string security_dir;
  std::string identity;  // a name of that directory ("linear_element/2", "manager", "kiosk")
  // Secured: the participant names whose authentication matters to this
  // process (AuthWatch watches only them); empty: every participant.
  std::vector<std::string> needed_peers;
  // Node::create waits this long first. Each secured participant that joins
  // authenticates with every one it discovers, and Fast DDS 2.9 sends each
  // handshake message to every participant it knows: a plant joining all at
  // once overflows the hosts' sockets and loses handshakes for good
  // (docs/RESULTS.md, "Security"); joined in turns, each join is a small
  // exchange with those already there.
  std::chrono::milliseconds join_delay{0};
};

// The files of `options`' identity, each checked readable; the error names
// the first that is not. Nothing to check without a security directory.
struct SecurityFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};
std::variant<SecurityFiles, std::string> security_files(const NodeOptions& options);

// The host and port of a Discovery Server's ADDR:PORT, or the error.
struct ServerAddress {
  std::string host;
  std::uint16_t port{0};
};
std::variant<ServerAddress, std::string> parse_server_address(const std::string& text);

// The IPv4 addresses of this host's interfaces that are up, loopback last.
std::vector<std::string> own_addresses();

// The error of a failed creation, naming what failed.
struct NodeError {
  std::string message;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  explicit Writer(dds::DataWriter* w) : writer_(w) {}
  // False when the sample could not be queued (resource limits, timeout).
  bool write(const T& sample) const { return writer_->write(const_cast<T*>(&sample)); }
  // Frees a keyed instance in the writer (see QosLimits).
  bool unregister(const T& key_sample) const {
    return writer_->unregister_instance(const_cast<T*>(&key_sample), dds::HANDLE_NIL) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  dds::DataWriter* raw() const { return writer_; }

 private:
  dds::DataWriter* writer_{nullptr};
};

template <class T>
class Reader {
 public:
  Reader() = default;
  explicit Reader(dds::DataReader* r) : reader_(r) {}
  // Takes every valid sample now in the reader; instance state changes
  // (unregistered, disposed) are dropped.
  std::vector<T> take() const {
    std::vector<T> out;
    T sample;
    dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
    }
    return out;
  }
  dds::DataReader* raw() const { return reader_; }

 private:
  dds::DataReader* reader_{nullptr};
};

// How a process of the plant ends (node.cpp, "Ending a process", says why):
// from keep_participants_to_exit() on, a Node destroyed deletes its writers
// and readers but leaves its participant to the end of the process, and
// exit_process() closes every Node still there, flushes the standard
// streams and ends the process with `code`, no participant deleted. A
// process that replaces its participant while it runs (Agent::rejoin) does
// so before either call: that old participant is deleted.
void keep_participants_to_exit();
[[noreturn]] void exit_process(int code);

class Node {
 public:
  static std::variant<std::unique_ptr<Node>, NodeError> create(const NodeOptions& options);
  // close(), then the participant is deleted (or, after
  // keep_participants_to_exit(), left to the end of the process).
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // Creating a writer or reader fails only on misuse (inconsistent QoS, a
  // topic name reused with another type): std::logic_error naming the topic.
  // Listeners must outlive the Node. `partitions` (mhm/wire/partitions.hpp)
  // puts it in a publisher or subscriber of those DDS partitions; none is
  // the default partition.
  using Partitions = std::vector<std::string>;
  template <class T>
  Writer<T> writer(const std::string& topic, const dds::DataWriterQos& qos, dds::DataWriterListener* listener = nullptr,
                   const Partitions& partitions = {}) {
    return Writer<T>(make_writer(topic_for<T>(topic), qos, listener, partitions));
  }
  template <class T>
  Reader<T> reader(const std::string& topic, const dds::DataReaderQos& qos, dds::DataReaderListener* listener = nullptr,
                   const Partitions& partitions = {}) {
    return Reader<T>(make_reader(topic_for<T>(topic), qos, listener, partitions));
  }

  // Deletes every writer and reader, their listeners called no more, once
  // each writer's samples are acknowledged by its matched readers or after
  // kLastSamplesWait in all: peers unmatch them at once. Creating endpoints
  // afterwards is misuse. Called again, it does nothing.
  void close();

  const NodeOptions& options() const { return options_; }
  // How this participant discovers the others, for its log: "multicast",
  // the unicast peers it probes (with the own host's), or the server.
  const std::string& discovery() const { return discovery_; }
  dds::DomainParticipant* participant() const { return participant_; }
  // Why this participant should be replaced by a new one, once; nullopt if
  // not: a participant dropped by its lease is heard again (LinkWatch), or,
  // secured, a peer discovered has not authenticated within
  // kAuthenticationBound (AuthWatch).
  std::optional<std::string> one_sided() {
    std::lock_guard<std::mutex> lock(watch_mutex_);
    if (auto why = watch_.take_reason()) return why;
    return auth_watch_.overdue(std::chrono::steady_clock::now());
  }
  bool secured() const { return !options_.security_dir.empty(); }
  bool needs(const std::string& participant_name) const {
    const auto& n = options_.needed_peers;
    return n.empty() || std::find(n.begin(), n.end(), participant_name) != n.end();
  }

 private:
  explicit Node(NodeOptions options);
  std::optional<NodeError> start();

  template <class T>
  dds::Topic* topic_for(const std::string& name) {
    return topic(name, dds::TypeSupport(new typename PubSubOf<T>::type()));
  }
  dds::Topic* topic(const std::string& name, dds::TypeSupport type);
  dds::DataWriter* make_writer(dds::Topic* t, const dds::DataWriterQos& qos, dds::DataWriterListener* l,
                               const Partitions& partitions);
  dds::DataReader* make_reader(dds::Topic* t, const dds::DataReaderQos& qos, dds::DataReaderListener* l,
                               const Partitions& partitions);
  dds::Publisher* publisher_in(const Partitions& partitions);
  dds::Subscriber* subscriber_in(const Partitions& partitions);

  std::optional<NodeError> choose_discovery(dds::DomainParticipantQos& qos);
  std::optional<NodeError> choose_security(dds::DomainParticipantQos& qos);
  // Why an entity could not be made: under security, the permissions.
  std::string refusal(const std::string& what, const std::string& topic, const Partitions& partitions) const;
  class DiscoveryListener;

  NodeOptions options_;
  bool closed_{false};
  std::string discovery_{"multicast"};
  std::mutex watch_mutex_;  // the discovery thread feeds watch_
  LinkWatch watch_;
  AuthWatch auth_watch_{kAuthenticationBound};
  std::unique_ptr<DiscoveryListener> discovery_listener_;  // outlives participant_
  dds::DomainParticipant* participant_{nullptr};
  std::map<Partitions, dds::Publisher*> publishers_;  // {} is the default partition
  std::map<Partitions, dds::Subscriber*> subscribers_;
  std::map<std::string, dds::Topic*> topics_;
};

}  // namespace mhm::wire
