// A client of the plant as another vendor's DDS would build it from
// idl/WIRE.md alone: its own types (mhm_foreign.idl, unbounded strings),
// the topics' names and QoS from the contract, UDP only. It sends one
// request and prints the replies to it, one line each:
//
//   reply <client's length> <client> ok=<0|1> code=<n> request=<id> reason=<text>
//
// A reply is to it when its `seq` is the request's and its `client` is the
// request's client or a start of it (the plant's wire may have cut it).
// Exit code 0 once one is printed, 2 when none came in --wait-ms, 1 on misuse.
//
//   mhm_foreign_client --domain D --client C --seq S --kind K --user U
//                      [--post P] [--disc D] [--wait-ms MS]

#include <chrono>
#include <cstdint>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "mhm_foreign.h"
#include "mhm_foreignPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

struct Args {
  int domain{-1};
  std::string client;
  std::uint64_t seq{1};
  int kind{0};
  std::string user;
  int post{0};
  int disc{0};
  int wait_ms{10000};
};

bool parse(int argc, char** argv, Args& a) {
  std::map<std::string, std::string> kv;
  for (int i = 1; i + 1 < argc; i += 2) kv[argv[i]] = argv[i + 1];
  if (argc % 2 == 0 || !kv.count("--domain") || !kv.count("--client")) return false;
  try {
    a.domain = std::stoi(kv["--domain"]);
    a.client = kv["--client"];
    if (kv.count("--seq")) a.seq = std::stoull(kv["--seq"]);
    if (kv.count("--kind")) a.kind = std::stoi(kv["--kind"]);
    if (kv.count("--user")) a.user = kv["--user"];
    if (kv.count("--post")) a.post = std::stoi(kv["--post"]);
    if (kv.count("--disc")) a.disc = std::stoi(kv["--disc"]);
    if (kv.count("--wait-ms")) a.wait_ms = std::stoi(kv["--wait-ms"]);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

template <class Status, class Entity, class Get>
bool matched_within(Entity* e, Get get, std::chrono::steady_clock::time_point until) {
  while (std::chrono::steady_clock::now() < until) {
    Status st;
    (e->*get)(st);
    if (st.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    std::cerr << "usage: mhm_foreign_client --domain D --client C [--seq S] [--kind K] [--user U] [--post P] "
                 "[--disc D] [--wait-ms MS]\n";
    return 1;
  }
  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
  pq.name("foreign_client");
  pq.transport().use_builtin_transports = false;
  pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(args.domain, pq);
  if (participant == nullptr) return 1;

  fdds::TypeSupport request_type(new mhm::wire::UserRequestPubSubType());
  fdds::TypeSupport reply_type(new mhm::wire::UserReplyPubSubType());
  request_type.register_type(participant);
  reply_type.register_type(participant);
  fdds::Topic* requests =
      participant->create_topic("mhm/user_request", request_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* replies =
      participant->create_topic("mhm/user_reply", reply_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);

  // WIRE.md: requests reliable, volatile, keep-all, in the default partition
  // (a kiosk's rights); replies reliable, transient-local, keep-last 2, up
  // to 1024 instances. Data sharing off.
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  wq.data_sharing().off();
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 2;
  rq.resource_limits().max_instances = 1024;
  rq.resource_limits().max_samples_per_instance = 2;
  rq.resource_limits().max_samples = 2048;
  rq.data_sharing().off();
  fdds::Publisher* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriter* writer = pub->create_datawriter(requests, wq);
  fdds::DataReader* reader = sub->create_datareader(replies, rq);
  int code = 1;
  if (writer != nullptr && reader != nullptr) {
    // A volatile request written before the manager's reader matched is lost.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    if (!matched_within<fdds::PublicationMatchedStatus>(writer, &fdds::DataWriter::get_publication_matched_status,
                                                        until) ||
        !matched_within<fdds::SubscriptionMatchedStatus>(reader, &fdds::DataReader::get_subscription_matched_status,
                                                         until)) {
      std::cerr << "the manager's request reader or reply writer never matched\n";
    } else {
      mhm::wire::UserRequest r;
      r.client(args.client);
      r.seq(args.seq);
      r.kind(static_cast<std::uint8_t>(args.kind));
      r.user(args.user);
      r.post(args.post);
      r.disc(args.disc);
      writer->write(&r);
      code = 2;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(args.wait_ms);
      while (code == 2 && std::chrono::steady_clock::now() < deadline) {
        mhm::wire::UserReply reply;
        fdds::SampleInfo info;
        while (reader->take_next_sample(&reply, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data || reply.seq() != args.seq || reply.client().empty() ||
              args.client.compare(0, reply.client().size(), reply.client()) != 0)
            continue;
          std::string reason = reply.reason();
          for (char& ch : reason)
            if (ch == '\n') ch = ' ';
          std::cout << "reply " << reply.client().size() << " " << reply.client() << " ok=" << reply.ok()
                    << " code=" << static_cast<int>(reply.code()) << " request=" << reply.request_id()
                    << " reason=" << reason << std::endl;
          code = 0;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return code;
}
