#include "mhm/agents/agent.hpp"

#include <algorithm>
#include <iostream>
#include <sstream>
#include <thread>

#include "mhm/agents/state_file.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"

namespace mhm::agents {

namespace dds = eprosima::fastdds::dds;

namespace {

constexpr auto kPollPeriod = std::chrono::milliseconds(50);  // how soon a signal is seen

bool addressed_to(const wire::AgentRef& ref, core::AgentId id) {
  return ref.kind() == static_cast<uint8_t>(id.kind) && ref.index() == id.index;
}

}  // namespace

// Runs on Fast DDS threads: takes, hands to the agent's enqueue functions.
class Agent::Listener : public dds::DataReaderListener, public dds::DataWriterListener {
 public:
  explicit Listener(Agent& agent) : agent_(agent) {}
  // By topic, not by entity: a match may come before the constructor has
  // stored the entity it belongs to, and Agent::rejoin replaces them while
  // these threads run.
  void on_data_available(dds::DataReader* reader) override {
    const auto& topic = reader->get_topicdescription()->get_name();
    if (topic == wire::topics::kCommand)
      agent_.on_commands(wire::Reader<wire::Command>(reader).take());
    else if (topic == wire::topics::kReport)
      agent_.on_reports(wire::Reader<wire::Report>(reader).take());
    else if (topic == wire::topics::kAgentStatus)
      agent_.on_statuses(wire::Reader<wire::AgentStatus>(reader).take());
    else if (topic == wire::topics::kPlantState)
      agent_.on_snapshots(wire::Reader<wire::PlantSnapshot>(reader).take());
  }
  void on_subscription_matched(dds::DataReader* reader, const dds::SubscriptionMatchedStatus& s) override {
    const auto& topic = reader->get_topicdescription()->get_name();
    if (topic == wire::topics::kCommand)
      agent_.on_match(s.last_publication_handle, Link::CommandWriter, s.current_count_change);
    else if (topic == wire::topics::kReport)
      agent_.on_match(s.last_publication_handle, Link::ReportWriter, s.current_count_change);
  }
  void on_publication_matched(dds::DataWriter* writer, const dds::PublicationMatchedStatus& s) override {
    if (writer->get_topic()->get_name() == wire::topics::kReport)
      agent_.on_match(s.last_subscription_handle, Link::ReportReader, s.current_count_change);
  }

 private:
  Agent& agent_;
};

Agent::Agent(core::AgentId id, const core::PlantConfig& cfg, AgentOptions options, std::unique_ptr<Device> device,
             std::unique_ptr<wire::Node> node)
    : id_(id),
      options_(options),
      loop_(id, cfg, options.loop, std::move(device)),
      listener_(std::make_unique<Listener>(*this)),
      node_(std::move(node)) {
  if (!options_.state_file.empty()) {
    bool loaded = false;
    wire::AgentActivity record;
    if (auto why = load_state(options_.state_file, id_, cfg, loop_.plant().truth, record, loaded)) {
      log("state file ignored: " + *why);
    } else if (loaded) {
      loop_.resume(record);
      log("resumed from " + options_.state_file);
    }
  }
  open_endpoints();
}

Agent::~Agent() { node_.reset(); }

void Agent::open_endpoints() {
  const core::PlantConfig& cfg = loop_.plant().config;
  wire::QosLimits limits = wire::limits_for(cfg);
  limits.liveliness_lease = options_.lease;
  // Writers before readers: our first status is out before peers' arrive.
  // Each in its DDS partitions: only who needs a sample hears it.
  const auto own = wire::partition_of(id_);
  report_writer_ = node_->writer<wire::Report>(wire::topics::kReport, wire::qos::stream_writer(), listener_.get(), own);
  status_writer_ = node_->writer<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_writer(limits),
                                                    nullptr, own);
  command_reader_ = node_->reader<wire::Command>(wire::topics::kCommand, wire::qos::stream_reader(), listener_.get(),
                                                 wire::command_partitions(id_, cfg));
  // A switching matrix mirrors nobody: no peer readers (the default
  // partition would be no partition of an agent).
  if (const auto peers = wire::peer_partitions(id_, cfg); !peers.empty()) {
    report_reader_ =
        node_->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), listener_.get(), peers);
    status_reader_ = node_->reader<wire::AgentStatus>(wire::topics::kAgentStatus,
                                                      wire::qos::agent_status_reader(limits), listener_.get(), peers);
  }
  // Whether the manager hears us, which our own matches cannot tell.
  snapshot_reader_ =
      node_->reader<wire::PlantSnapshot>(wire::topics::kPlantState, wire::qos::snapshot_reader(), listener_.get());
}

// After a stall longer than about the participant lease, the others may have
// dropped our participant while we did not drop theirs: Fast DDS 2.9 then
// never delivers our statuses again (docs/ARCHITECTURE.md, "When an agent is
// dead"). A new participant is discovered afresh by everyone; our own state
// is kept.
void Agent::rejoin(const AgentSignals& signals, const std::string& why) {
  log(why + ": joining again as a new participant");
  wire::NodeOptions options = node_->options();
  options.join_delay = {};  // the turn was for the start
  report_writer_ = {};
  status_writer_ = {};
  command_reader_ = {};
  report_reader_ = {};
  status_reader_ = {};
  snapshot_reader_ = {};
  node_.reset();  // no callback of its listeners after this
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Match counts are the old participant's; commands and peers' news stay.
    std::erase_if(events_, [](const Event& e) { return std::holds_alternative<Match>(e); });
  }
  matched_.clear();
  manager_link_.reset();
  // The manager gives us nothing until we are back in service.
  loop_.forget_peers();
  while (!signals.stop.load()) {
    auto made = wire::Node::create(options);
    if (auto* node = std::get_if<std::unique_ptr<wire::Node>>(&made)) {
      node_ = std::move(*node);
      break;
    }
    log("cannot join again: " + std::get<wire::NodeError>(made).message);
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  if (!node_) return;  // stopped meanwhile
  open_endpoints();
  publish_status(true);
}

// ---------------------------------------------------------------- DDS threads

void Agent::on_commands(std::vector<wire::Command> commands) {
  for (auto& c : commands) {
    const bool mine = addressed_to(c.agent(), id_);
    auto checked = wire::from_wire(c, loop_.plant().config);
    if (const auto* a = wire::value(checked)) {
      if (mine)
        enqueue(OwnCommand{*a});
      else
        enqueue(PeerCommand{*a});
    } else if (mine) {
      enqueue(Malformed{c, wire::error(checked)});
    }
  }
}

void Agent::on_reports(std::vector<wire::Report> reports) {
  for (auto& r : reports) {
    if (addressed_to(r.action().agent(), id_)) continue;
    auto checked = wire::from_wire(r, loop_.plant().config);
    if (const auto* rr = wire::value(checked)) enqueue(PeerReport{rr->action, rr->report.ok, rr->report.reason});
  }
}

void Agent::on_statuses(std::vector<wire::AgentStatus> statuses) {
  for (auto& s : statuses) {
    if (s.kind() == static_cast<uint8_t>(id_.kind) && s.index() == id_.index) continue;
    enqueue(PeerStatus{std::move(s)});
  }
}

void Agent::on_snapshots(const std::vector<wire::PlantSnapshot>& snapshots) {
  const wire::AgentRef me = wire::to_wire(id_);
  for (const auto& s : snapshots)
    enqueue(ManagerSaid{std::find(s.lost().begin(), s.lost().end(), me) != s.lost().end()});
}

void Agent::on_match(const dds::InstanceHandle_t& remote, Link link, int change) {
  if (change != 0) enqueue(Match{eprosima::fastrtps::rtps::iHandle2GUID(remote).guidPrefix, link, change});
}

void Agent::enqueue(Event e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back(std::move(e));
  }
  wake_.notify_one();
}

// ---------------------------------------------------------------- agent thread

std::deque<Agent::Event> Agent::wait_events(Clock::time_point until) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_until(lock, until, [this] { return !events_.empty(); });
  std::deque<Event> out;
  out.swap(events_);
  return out;
}

int Agent::run(AgentSignals& signals) {
  // The manager says when we are in service; our own start and stop are
  // news only with a fault armed, or when asked for every line.
  if (options_.loop.verbose || loop_.fault() != Fault::None) {
    std::ostringstream o;
    o << "ready (time scale " << options_.loop.time_scale << ", fault " << to_string(loop_.fault()) << ")";
    log(o.str());
  }
  publish_status(true);
  Clock::time_point last_turn = Clock::now();
  while (!signals.stop.load()) {
    // A turn takes at most kPollPeriod; a gap this long is the whole process stalled.
    if (Clock::now() - last_turn > wire::kParticipantLease - std::chrono::seconds(2))
      rejoin(signals, "stalled for about the participant lease");
    // A link lost one way past the participant lease (mhm/wire/link_watch.hpp).
    else if (auto why = node_->one_sided())
      rejoin(signals, *why);
    else if (auto gap = manager_link_.check(matched_, Clock::now()))
      rejoin(signals, *gap);
    if (!node_) break;
    last_turn = Clock::now();
    arm_from(signals);
    Clock::time_point until = Clock::now() + kPollPeriod;
    if (const auto wake = loop_.next_wake()) until = std::min(until, *wake);
    until = std::min(until, status_written_ + status_refresh());
    for (const auto& e : wait_events(until)) handle(e, Clock::now());
    loop_.tick(Clock::now());
    flush();
    // A status every fifth of the lease, changed or not: the manager takes
    // us for alive while they come (AgentDirectory in agent_directory.hpp).
    if (Clock::now() >= status_written_ + status_refresh()) publish_status(true);
  }
  if (options_.loop.verbose) log("stopping");
  return 0;
}

void Agent::handle(const Event& e, Clock::time_point now) {
  if (const auto* m = std::get_if<Malformed>(&e))
    loop_.malformed(m->command, m->reason);
  else if (const auto* c = std::get_if<OwnCommand>(&e))
    loop_.command(c->action, now);
  else if (const auto* p = std::get_if<PeerCommand>(&e))
    loop_.peer_command(p->action, now);
  else if (const auto* r = std::get_if<PeerReport>(&e))
    loop_.peer_report(r->action, r->ok, r->reason, now);
  else if (const auto* s = std::get_if<PeerStatus>(&e))
    loop_.peer_status(s->status, now);
  else if (const auto* said = std::get_if<ManagerSaid>(&e))
    manager_link_.snapshot(said->lists_us_lost, now);
  else
    handle(std::get<Match>(e));
  flush();
}

// Said in our status: the manager sends us nothing before we hear it, nor
// hands a disc between us and a peer before our reports reach each other
// (mhm.idl EndpointMatch).
void Agent::handle(const Match& m) {
  wire::Matched& now = matched_[m.participant];
  std::uint16_t& count = m.link == Link::CommandWriter  ? now.command_writers
                         : m.link == Link::ReportReader ? now.report_readers
                                                        : now.report_writers;
  count = static_cast<std::uint16_t>(std::max(0, count + m.change));
  if (now == wire::Matched{}) matched_.erase(m.participant);
  publish_status();
}

void Agent::arm_from(AgentSignals& signals) {
  const int f = signals.arm.exchange(0);
  if (f == 0) return;
  loop_.arm(static_cast<Fault>(f));
  flush();
}

void Agent::flush() {
  Outbox out = loop_.take();
  for (const auto& line : out.log) log(line);
  // The record before the reports: what the manager hears done is on disk
  // for a restart to read back.
  std::optional<wire::AgentStatus> status;
  if (out.status_changed) status = current_status();
  if (status && !out.reports.empty()) save_record(*status);
  for (const auto& r : out.reports)
    if (!report_writer_.write(r))
      log("report of action " + std::to_string(r.action().action_id()) + " could not be written");
  if (status) publish(*status, false);
}

wire::AgentStatus Agent::current_status() const {
  wire::AgentActivity act = loop_.activity();
  act.matched = matched_;
  return wire::status_of(id_, loop_.plant().truth, act);
}

void Agent::save_record(const wire::AgentStatus& s) {
  if (options_.state_file.empty() || (last_saved_ && same_record(s, *last_saved_))) return;
  if (save_state(options_.state_file, s))
    last_saved_ = s;
  else
    log("state file " + options_.state_file + " could not be written");
}

void Agent::publish_status(bool force) { publish(current_status(), force); }

void Agent::publish(const wire::AgentStatus& s, bool force) {
  if (!force && last_status_ && s == *last_status_) return;
  save_record(s);
  if (!status_writer_.write(s)) log("status could not be written");
  last_status_ = s;
  status_written_ = Clock::now();
}

Clock::duration Agent::status_refresh() const { return options_.lease / 5; }

// One line per event, flushed: the launcher prefixes it with our name.
void Agent::log(const std::string& line) const { std::cout << line << std::endl; }

}  // namespace mhm::agents
