#include "mhm/wire/node.hpp"

#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <arpa/inet.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace mhm::wire {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::types::ReturnCode_t;

const char* to_string(Transport t) {
  switch (t) {
    case Transport::Udp:
      return "udp";
    case Transport::Shm:
      return "shm";
    case Transport::Builtin:
      return "default";
  }
  return "?";
}

std::optional<Transport> parse_transport(const std::string& text) {
  if (text == "udp") return Transport::Udp;
  if (text == "shm") return Transport::Shm;
  if (text == "default") return Transport::Builtin;
  return std::nullopt;
}

namespace {

// Peers probed per initial-peer address: every process of a plant on one
// host (23) gets its own participant id, and 2.9 probes only ids 0 to 4.
constexpr uint32_t kInitialPeersRange = 32;

// A secured participant's socket buffers. Fast DDS 2.9 sends each PKI-DH
// handshake message (2-3 KB, certificates in it) to every participant it
// knows, so a plant that starts at once overflows the kernel's default
// receive buffer (212992 bytes) and loses handshake messages: the host's
// "receive buffer errors" (/proc/net/snmp) count them. The kernel caps it
// at net.core.rmem_max.
constexpr uint32_t kSecuredSocketBuffer = 4 * 1024 * 1024;

void choose_transport(dds::DomainParticipantQos& qos, Transport t, bool has_peers, bool secured) {
  auto& tq = qos.transport();
  switch (t) {
    case Transport::Builtin:
      return;
    case Transport::Udp: {
      tq.use_builtin_transports = false;
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      if (has_peers) udp->maxInitialPeersRange = kInitialPeersRange;
      if (secured) {
        udp->receiveBufferSize = kSecuredSocketBuffer;
        udp->sendBufferSize = kSecuredSocketBuffer;
      }
      tq.user_transports.push_back(udp);
      return;
    }
    case Transport::Shm:
      tq.use_builtin_transports = false;
      tq.user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
      return;
  }
}

// An IPv4 address or a host name (a compose service); nullopt if unresolvable.
std::optional<Locator_t> peer_locator(const std::string& peer) {
  std::string ip = peer;
  if (!IPLocator::isIPv4(peer)) {
    const auto resolved = IPLocator::resolveNameDNS(peer).first;
    if (resolved.empty()) return std::nullopt;
    ip = *resolved.begin();
  }
  Locator_t loc;
  if (!IPLocator::setIPv4(loc, ip)) return std::nullopt;
  return loc;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : " ") + i;
  return out;
}

}  // namespace

std::variant<ServerAddress, std::string> parse_server_address(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    return "discovery server '" + text + "' is not ADDR:PORT (for example 10.0.0.1:11811)";
  const std::string port = text.substr(colon + 1);
  if (!std::all_of(port.begin(), port.end(), [](unsigned char c) { return std::isdigit(c) != 0; }) || port.size() > 5 ||
      std::stoi(port) < 1 || std::stoi(port) > 65535)
    return "discovery server '" + text + "': port '" + port + "' is not 1..65535";
  return ServerAddress{text.substr(0, colon), static_cast<std::uint16_t>(std::stoi(port))};
}

namespace {

// An identity names a directory below the security directory: no way out of it.
std::optional<std::string> bad_identity(const std::string& id) {
  if (id.empty()) return "the identity is empty";
  if (id.front() == '/' || id.back() == '/') return "identity '" + id + "' starts or ends with '/'";
  std::size_t from = 0;
  while (from <= id.size()) {
    const auto to = std::min(id.find('/', from), id.size());
    const std::string part = id.substr(from, to - from);
    if (part.empty() || part == "." || part == "..") return "identity '" + id + "' has an empty, . or .. part";
    from = to + 1;
  }
  return std::nullopt;
}

}  // namespace

std::variant<SecurityFiles, std::string> security_files(const NodeOptions& options) {
  const std::string& dir = options.security_dir;
  if (auto why = bad_identity(options.identity)) return *why;
  const std::string own = dir + "/" + options.identity + "/";
  SecurityFiles f{dir + "/ca.pem", own + "cert.pem",        own + "key.pem",
                  dir + "/ca.pem", dir + "/governance.p7s", own + "permissions.p7s"};
  for (const std::string* file : {&f.identity_ca, &f.governance, &f.certificate, &f.private_key, &f.permissions}) {
    if (std::ifstream(*file).good()) continue;
    return "security: cannot read " + *file + " (identity '" + options.identity + "' of " + dir +
           ": make it with launch/make-pki.sh)";
  }
  return f;
}

std::vector<std::string> own_addresses() {
  std::vector<std::string> out;
  std::vector<std::string> loopback;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET || !(i->ifa_flags & IFF_UP)) continue;
    char text[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
    ((i->ifa_flags & IFF_LOOPBACK) ? loopback : out).emplace_back(text);
  }
  ::freeifaddrs(list);
  out.insert(out.end(), loopback.begin(), loopback.end());
  return out;
}

// Discovery events of other participants into the LinkWatch (a Fast DDS
// thread: it only records). A participant left to the end of the process
// outlives its Node: detach() makes its events no one's.
class Node::DiscoveryListener : public dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(Node& node) : node_(node) {}
  void detach() {
    std::lock_guard<std::mutex> lock(detach_mutex_);
    detached_ = true;
  }
  void on_participant_discovery(dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    std::lock_guard<std::mutex> detach_lock(detach_mutex_);
    if (detached_) return;
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    std::lock_guard<std::mutex> lock(node_.watch_mutex_);
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
        node_.watch_.discovered(guid.str());
        // Announcements are heard before authentication (Fast DDS starts it
        // on discovery): the watch waits for it.
        if (node_.secured() && node_.needs(info.info.m_participantName.to_string())) {
          node_.auth_watch_.discovered(guid.str(), info.info.m_participantName.to_string(),
                                       std::chrono::steady_clock::now());
        }
        break;
      case Status::DROPPED_PARTICIPANT:
        node_.watch_.dropped(guid.str(), info.info.m_participantName.to_string());
        node_.auth_watch_.gone(guid.str());
        break;
      case Status::REMOVED_PARTICIPANT:
        node_.watch_.left(guid.str());
        node_.auth_watch_.gone(guid.str());
        break;
      case Status::CHANGED_QOS_PARTICIPANT:
        break;
    }
  }
  void onParticipantAuthentication(dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    std::ostringstream guid;
    guid << info.guid.guidPrefix;
    std::lock_guard<std::mutex> lock(node_.watch_mutex_);
    if (info.status == Status::AUTHORIZED_PARTICIPANT)
      node_.auth_watch_.authorized(guid.str());
    else
      node_.auth_watch_.refused(guid.str());
  }

 private:
  Node& node_;
  std::mutex detach_mutex_;
  bool detached_{false};
};

std::variant<std::unique_ptr<Node>, NodeError> Node::create(const NodeOptions& options) {
  if (options.domain < 0 || options.domain > kMaxDomain) {
    return NodeError{"DDS domain " + std::to_string(options.domain) + " is out of range (0.." +
                     std::to_string(kMaxDomain) + ")"};
  }
  if (options.join_delay.count() > 0) std::this_thread::sleep_for(options.join_delay);
  std::unique_ptr<Node> node(new Node(options));
  if (auto err = node->start()) return *err;
  return node;
}

std::optional<NodeError> Node::start() {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options_.name);
  choose_transport(qos, options_.transport, !options_.initial_peers.empty(), secured());
  // A whole plant starts at once on a loaded host: keep announcing for about
  // a second (default 5 x 100 ms), so a participant that was not up yet is
  // found now, not at the next periodic announcement 3 s later.
  auto& announcements = qos.wire_protocol().builtin.discovery_config.initial_announcements;
  announcements.count = 10;
  announcements.period = eprosima::fastrtps::Duration_t(0, 100'000'000);
  // Not how a dead agent is noticed: its statuses stop, and the manager
  // tells it from that within the agent's 1 s lease (AgentDirectory). The
  // participant lease is long because a lease that expires on one side only
  // (a process stalled longer than it, a link lost one way) leaves Fast DDS
  // 2.9 with writers that lost their remote readers and never match them
  // again (seen: tests/faults AgentStalled); an agent that stalled this long
  // joins again as a new participant (Agent::rejoin). A peer must be silent
  // for ten announcements in a row to be dropped; a killed one is cleaned up
  // 10 s on.
  qos.wire_protocol().builtin.discovery_config.leaseDuration =
      eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(kParticipantLease.count()), 0);
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  if (auto err = choose_discovery(qos)) return err;
  if (auto err = choose_security(qos)) return err;
  // Discovery events only (no status mask): data stays with each entity's own listener.
  discovery_listener_ = std::make_unique<DiscoveryListener>(*this);
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(options_.domain), qos, discovery_listener_.get(), dds::StatusMask::none());
  if (!participant_) {
    // With security the likely cause is the identity's files disagreeing
    // (a certificate of another CA, permissions for another subject, a
    // permissions file not signed by the CA): Fast DDS only logs it.
    return NodeError{"cannot create a DDS participant on domain " + std::to_string(options_.domain) +
                     " with transport " + to_string(options_.transport) +
                     (options_.security_dir.empty()
                          ? std::string()
                          : " and the identity '" + options_.identity + "' of " + options_.security_dir +
                                " (its certificate, key and permissions must be signed by its ca.pem, the "
                                "permissions' subject the certificate's)")};
  }
  if (!publisher_in({}) || !subscriber_in({})) return NodeError{"cannot create the DDS publisher/subscriber"};
  if (discovery_ != "multicast") std::clog << options_.name << ": discovery " << discovery_ << std::endl;
  return std::nullopt;
}

std::optional<NodeError> Node::choose_discovery(dds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  if (!options_.discovery_server.empty()) {
    if (!options_.initial_peers.empty()) return NodeError{"--peer and --discovery-server exclude each other"};
    auto parsed = parse_server_address(options_.discovery_server);
    if (auto* err = std::get_if<std::string>(&parsed)) return NodeError{*err};
    const auto& server = std::get<ServerAddress>(parsed);
    auto loc = peer_locator(server.host);
    if (!loc) return NodeError{"discovery server '" + server.host + "' is neither an IPv4 address nor a known host"};
    loc->port = server.port;
    eprosima::fastdds::rtps::RemoteServerAttributes remote;
    // fast-discovery-server -i 0 takes the default prefix of server 0.
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, remote.guidPrefix);
    remote.metatrafficUnicastLocatorList.push_back(*loc);
    builtin.discovery_config.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers.push_back(remote);
    discovery_ = "by the server " + options_.discovery_server + " (server id 0, no multicast)";
    return std::nullopt;
  }
  if (options_.initial_peers.empty()) return std::nullopt;
  // Without multicast, processes on one host find each other only when
  // their own host is among the peers (FASTDDS-NOTES): it is added here, so
  // a board's --peer lists only the others.
  std::vector<std::string> peers = options_.initial_peers;
  std::vector<std::string> added;
  for (const auto& own : own_addresses()) {
    if (std::find(peers.begin(), peers.end(), own) != peers.end()) continue;
    // Loopback only when the host has no other address (peers then are local).
    if (own.rfind("127.", 0) == 0 && !added.empty()) continue;
    peers.push_back(own);
    added.push_back(own);
  }
  for (const auto& peer : peers) {
    auto loc = peer_locator(peer);
    if (!loc) return NodeError{"initial peer '" + peer + "' is neither an IPv4 address nor a known host"};
    builtin.initialPeersList.push_back(*loc);
  }
  // An empty unicast metatraffic locator (any interface, the well-known
  // port) and no multicast one: discovery is unicast only.
  builtin.metatrafficUnicastLocatorList.push_back(Locator_t{});
  builtin.metatrafficMulticastLocatorList.clear();
  discovery_ = "by unicast peers " + joined(options_.initial_peers) + " and this host's " + joined(added) +
               " (no multicast, participant ids 0.." + std::to_string(kInitialPeersRange - 1) + " probed)";
  return std::nullopt;
}

// The builtin plugins of the DDS Security specification, as Fast DDS 2.9
// names them; what is protected is the governance's to say (make-pki.sh:
// everything), what this identity may do its permissions'.
std::optional<NodeError> Node::choose_security(dds::DomainParticipantQos& qos) {
  if (options_.security_dir.empty()) return std::nullopt;
  auto files = security_files(options_);
  if (auto* err = std::get_if<std::string>(&files)) return NodeError{*err};
  const auto& f = std::get<SecurityFiles>(files);
  auto& props = qos.properties().properties();
  const auto uri = [](const std::string& path) { return "file://" + path; };
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return std::nullopt;
}

std::string Node::refusal(const std::string& what, const std::string& topic, const Partitions& partitions) const {
  if (options_.security_dir.empty()) return "cannot create a DDS " + what + " on " + topic + " (inconsistent QoS?)";
  std::string in;
  for (const auto& p : partitions) in += (in.empty() ? "" : ", ") + p;
  return "cannot create a DDS " + what + " on " + topic + " in partition " + (in.empty() ? "(default)" : in) +
         ": not allowed by the permissions of identity '" + options_.identity + "' (" + options_.security_dir + ")";
}

// Ending a process. Fast DDS 2.9 can abort a process on an assertion
// (PDP.cpp:1140, `GUID_t::unknown() != remote_participant->m_guid`) when a
// peer's participant is removed on a receive thread, the one that takes the
// peer's goodbye (the unregister that delete_participant sends), while the
// event thread runs that peer's lease check: remove_remote_participant
// cancels the timer and clears the record, but a check already triggered
// still runs, on the cleared record. A plant that stops sent a goodbye from
// each of its participants to every other (docs/RESULTS.md, "How the plant
// stops"). Upstream has not fixed it, and Debian's build keeps assertions.
// No goodbye, no race: a process ends without deleting its participant.
// Its writers and readers are deleted first (close()), after their last
// samples are acknowledged, so peers unmatch them at once (the manager sees
// an agent's orderly stop as before); the participant itself is dropped by
// each peer's lease 10 s later, on that peer's event thread, where no check
// can race it. The process then ends
// with _exit (static destructors would delete the participant): the kernel
// takes back the sockets; with shared memory (--transport shm or default),
// the segments stay in /dev/shm until `fastdds shm clean`, and a port
// whose owner is gone is taken over by the next start (Fast DDS checks its
// lock). A participant replaced while the process runs (Agent::rejoin) is
// still deleted: its announcements would go on otherwise.
namespace {

struct LiveNodes {
  std::mutex mutex;
  std::set<Node*> nodes;
  bool keep_participants{false};
};

LiveNodes& live_nodes() {
  static auto* live = new LiveNodes;  // never destroyed: still used at exit
  return *live;
}

}  // namespace

void keep_participants_to_exit() {
  auto& live = live_nodes();
  std::lock_guard<std::mutex> lock(live.mutex);
  live.keep_participants = true;
}

void exit_process(int code) {
  {
    auto& live = live_nodes();
    std::lock_guard<std::mutex> lock(live.mutex);
    live.keep_participants = true;
    for (Node* node : live.nodes) node->close();
  }
  std::cout.flush();
  std::clog.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::_exit(code);
}

Node::Node(NodeOptions options) : options_(std::move(options)) {
  auto& live = live_nodes();
  std::lock_guard<std::mutex> lock(live.mutex);
  live.nodes.insert(this);
}

void Node::close() {
  if (closed_ || !participant_) return;
  closed_ = true;
  const auto deadline = std::chrono::steady_clock::now() + kLastSamplesWait;
  for (const auto& [partitions, publisher] : publishers_) {
    std::vector<dds::DataWriter*> writers;
    publisher->get_datawriters(writers);
    for (dds::DataWriter* w : writers) {
      const auto left =
          std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      w->wait_for_acknowledgments(
          eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(left.count() / 1'000'000'000),
                                         static_cast<std::uint32_t>(left.count() % 1'000'000'000)));
    }
  }
  // Readers first, so no listener runs while the rest goes.
  participant_->delete_contained_entities();
  publishers_.clear();
  subscribers_.clear();
  topics_.clear();
}

Node::~Node() {
  bool keep = false;
  {
    auto& live = live_nodes();
    std::lock_guard<std::mutex> lock(live.mutex);
    live.nodes.erase(this);
    keep = live.keep_participants;
  }
  if (!participant_) return;
  close();
  if (keep) {
    discovery_listener_->detach();
    discovery_listener_.release();  // the participant's until the process ends
    return;
  }
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Node::topic(const std::string& name, dds::TypeSupport type) {
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::logic_error("topic " + name + " already has type " + it->second->get_type_name());
    }
    return it->second;
  }
  const std::string type_name = type.get_type_name();
  if (!participant_->find_type(type_name).get() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::logic_error("cannot register DDS type " + type_name);
  }
  dds::Topic* t = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::logic_error("cannot create DDS topic " + name);
  topics_.emplace(name, t);
  return t;
}

namespace {

// The publisher or subscriber of `partitions`, made on first use: one per
// partition set, shared by every writer or reader in it.
template <class Entity, class Qos, class Create>
Entity* entity_in(std::map<Node::Partitions, Entity*>& made, const Node::Partitions& partitions, Qos qos,
                  Create create) {
  if (auto it = made.find(partitions); it != made.end()) return it->second;
  for (const auto& p : partitions) qos.partition().push_back(p.c_str());
  Entity* e = create(qos);
  if (e) made.emplace(partitions, e);
  return e;
}

}  // namespace

dds::Publisher* Node::publisher_in(const Partitions& partitions) {
  return entity_in(publishers_, partitions, dds::PUBLISHER_QOS_DEFAULT,
                   [this](const dds::PublisherQos& q) { return participant_->create_publisher(q); });
}

dds::Subscriber* Node::subscriber_in(const Partitions& partitions) {
  return entity_in(subscribers_, partitions, dds::SUBSCRIBER_QOS_DEFAULT,
                   [this](const dds::SubscriberQos& q) { return participant_->create_subscriber(q); });
}

dds::DataWriter* Node::make_writer(dds::Topic* t, const dds::DataWriterQos& qos, dds::DataWriterListener* l,
                                   const Partitions& partitions) {
  dds::Publisher* publisher = publisher_in(partitions);
  if (!publisher) throw std::logic_error("cannot create a DDS publisher for " + t->get_name());
  dds::DataWriter* w = publisher->create_datawriter(t, qos, l);
  if (!w) throw std::logic_error(refusal("writer", t->get_name(), partitions));
  return w;
}

dds::DataReader* Node::make_reader(dds::Topic* t, const dds::DataReaderQos& qos, dds::DataReaderListener* l,
                                   const Partitions& partitions) {
  dds::Subscriber* subscriber = subscriber_in(partitions);
  if (!subscriber) throw std::logic_error("cannot create a DDS subscriber for " + t->get_name());
  dds::DataReader* r = subscriber->create_datareader(t, qos, l);
  if (!r) throw std::logic_error(refusal("reader", t->get_name(), partitions));
  return r;
}

}  // namespace mhm::wire
