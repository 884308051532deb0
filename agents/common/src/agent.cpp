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
using core::ActionKind;
using core::AgentKind;
using core::PlaceKind;

namespace {

constexpr auto kPollPeriod = std::chrono::milliseconds(50);  // how soon a signal is seen
// The manager sends a command as soon as it has the report that enables it
// (the gripper placed a disc on the player's tray: load). That report reaches
// this agent on another path and may come later than the command, so a
// refused command is retried for this long before the refusal is reported.
constexpr auto kPeerGrace = std::chrono::milliseconds(300);
constexpr auto kRetryPeriod = std::chrono::milliseconds(5);

bool addressed_to(const wire::AgentRef& ref, core::AgentId id) {
  return ref.kind() == static_cast<uint8_t>(id.kind) && ref.index() == id.index;
}

// Peer actions that hold an interlock while they run.
bool engages_carousel(const core::Action& a) {
  return a.agent.kind == AgentKind::LinearElement && (a.kind == ActionKind::Pick || a.kind == ActionKind::Place) &&
         a.place.kind == PlaceKind::CarouselSlot;
}

const char* fault_name(sim::Fault f) {
  switch (f) {
    case sim::Fault::None: return "none";
    case sim::Fault::FailNext: return "fail-next";
    case sim::Fault::HangNext: return "hang-next";
    case sim::Fault::Jam: return "jam";
  }
  return "?";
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
    if (topic == wire::topics::kCommand) agent_.on_commands(wire::Reader<wire::Command>(reader).take());
    else if (topic == wire::topics::kReport) agent_.on_reports(wire::Reader<wire::Report>(reader).take());
    else if (topic == wire::topics::kAgentStatus) agent_.on_statuses(wire::Reader<wire::AgentStatus>(reader).take());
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

Agent::Agent(core::AgentId id, const core::PlantConfig& cfg, AgentOptions options, std::unique_ptr<wire::Node> node)
    : id_(id),
      options_(options),
      plant_(cfg),
      device_(sim::make_device(id, cfg)),
      listener_(std::make_unique<Listener>(*this)),
      node_(std::move(node)) {
  if (options_.inject != sim::Fault::None) device_->inject(options_.inject);
  if (!options_.state_file.empty()) {
    bool loaded = false;
    if (auto why = load_state(options_.state_file, id_, cfg, plant_.truth, loaded)) log("state file ignored: " + *why);
    else if (loaded) log("resumed from " + options_.state_file);
  }
  open_endpoints();
}

Agent::~Agent() { node_.reset(); }

void Agent::open_endpoints() {
  const core::PlantConfig& cfg = plant_.config;
  wire::QosLimits limits = wire::limits_for(cfg);
  limits.liveliness_lease = options_.lease;
  // Writers before readers: our first status is out before peers' arrive.
  // Each in its DDS partitions: only who needs a sample hears it.
  const auto own = wire::partition_of(id_);
  report_writer_ =
      node_->writer<wire::Report>(wire::topics::kReport, wire::qos::stream_writer(), listener_.get(), own);
  status_writer_ = node_->writer<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_writer(limits),
                                                    nullptr, own);
  command_reader_ = node_->reader<wire::Command>(wire::topics::kCommand, wire::qos::stream_reader(), listener_.get(),
                                                 wire::command_partitions(id_, cfg));
  // A switching matrix mirrors nobody: no peer readers (the default
  // partition would be no partition of an agent).
  if (const auto peers = wire::peer_partitions(id_, cfg); !peers.empty()) {
    report_reader_ =
        node_->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), listener_.get(), peers);
    status_reader_ = node_->reader<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_reader(limits),
                                                      listener_.get(), peers);
  }
}

// After a stall longer than about the participant lease, the others may have
// dropped our participant while we did not drop theirs: Fast DDS 2.9 then
// never delivers our statuses again (docs/ARCHITECTURE.md, "When an agent is
// dead"). A new participant is discovered afresh by everyone; our own state
// is kept.
void Agent::rejoin(const AgentSignals& signals, const std::string& why) {
  log(why + ": joining again as a new participant");
  const wire::NodeOptions options = node_->options();
  report_writer_ = {};
  status_writer_ = {};
  command_reader_ = {};
  report_reader_ = {};
  status_reader_ = {};
  node_.reset();  // no callback of its listeners after this
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Match counts are the old participant's; commands and peers' news stay.
    std::erase_if(events_, [](const Event& e) { return std::holds_alternative<Match>(e); });
  }
  activity_.matched.clear();
  manager_link_.reset();
  // Peers' reports of the stall are lost to us: learn their parts again from
  // their statuses, as at a start, and hold no interlock from before (the
  // manager gives us nothing until we are back in service).
  synced_peers_.clear();
  std::fill(plant_.engaged_with_carousel.begin(), plant_.engaged_with_carousel.end(), false);
  plant_.carousel_rotating = false;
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
    auto checked = wire::from_wire(c, plant_.config);
    if (const auto* a = wire::value(checked)) {
      if (mine) enqueue(OwnCommand{*a});
      else if (engages_carousel(*a) || a->kind == ActionKind::Rotate) enqueue(PeerCommand{*a});
    } else if (mine) {
      enqueue(Malformed{c, wire::error(checked)});
    }
  }
}

void Agent::on_reports(std::vector<wire::Report> reports) {
  for (auto& r : reports) {
    if (addressed_to(r.action().agent(), id_)) continue;
    auto checked = wire::from_wire(r, plant_.config);
    if (const auto* rr = wire::value(checked)) enqueue(PeerReport{rr->action, rr->report.ok});
  }
}

void Agent::on_statuses(std::vector<wire::AgentStatus> statuses) {
  for (auto& s : statuses) {
    if (s.kind() == static_cast<uint8_t>(id_.kind) && s.index() == id_.index) continue;
    enqueue(PeerStatus{std::move(s)});
  }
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
  std::ostringstream o;
  o << "ready (time scale " << options_.time_scale << ", fault " << fault_name(device_->fault()) << ")";
  log(o.str());
  publish_status(true);
  Clock::time_point last_turn = Clock::now();
  while (!signals.stop.load()) {
    // A turn takes at most kPollPeriod; a gap this long is the whole process stalled.
    if (Clock::now() - last_turn > wire::kParticipantLease - std::chrono::seconds(2))
      rejoin(signals, "stalled for about the participant lease");
    // A link lost one way past the participant lease (mhm/wire/link_watch.hpp).
    else if (auto why = node_->one_sided()) rejoin(signals, *why);
    else if (auto gap = manager_link_.check(activity_.matched, Clock::now())) rejoin(signals, *gap);
    if (!node_) break;
    last_turn = Clock::now();
    arm_from(signals);
    Clock::time_point until = Clock::now() + kPollPeriod;
    if (current_) until = std::min(until, current_->ends);
    if (retry_at_) until = std::min(until, *retry_at_);
    until = std::min(until, status_written_ + status_refresh());
    for (const auto& e : wait_events(until)) handle(e);
    if (current_ && Clock::now() >= current_->ends) finish_current();
    if (!current_) start_next();
    // A status every fifth of the lease, changed or not: the manager takes
    // us for alive while they come (AgentDirectory in manager_node.hpp).
    if (Clock::now() >= status_written_ + status_refresh()) publish_status(true);
  }
  log("stopping");
  return 0;
}

void Agent::handle(const Event& e) {
  std::visit([this](const auto& ev) { handle(ev); }, e);
}

void Agent::handle(const Malformed& m) {
  log("malformed command " + std::to_string(m.command.action_id()) + ": " + m.reason);
  ++activity_.actions_failed;
  wire::Report r;
  r.action(m.command);
  r.ok(false);
  r.reason(m.reason.substr(0, 256));
  report_writer_.write(r);
  publish_status();
}

void Agent::handle(const OwnCommand& c) {
  pending_.push_back(Pending{c.action, Clock::now()});
  if (!current_) start_next();
}

void Agent::handle(const PeerCommand& c) { interlock(c.action, true); }

void Agent::handle(const PeerReport& r) {
  interlock(r.action, false);
  if (!r.ok) return;
  // We hear only our peers (mhm/wire/partitions.hpp): the report is the
  // truth even where our picture of the rest of the plant is stale.
  plant_.truth.mirror(r.action);
  publish_status();  // only if our own part changed (a disc on our tray, in our slot)
}

void Agent::handle(const PeerStatus& s) {
  wire::AgentRef ref;
  ref.kind(s.status.kind());
  ref.index(s.status.index());
  const auto peer = wire::from_wire(ref, plant_.config);
  if (!wire::value(peer) || synced_peers_.count(*wire::value(peer))) return;
  synced_peers_.insert(*wire::value(peer));
  // A late starter learns its peers' parts; our own part stays our own truth.
  const wire::AgentStatus mine = wire::status_of(id_, plant_.truth, activity_);
  if (auto err = wire::adopt_status(s.status, plant_.config, plant_.truth)) {
    log("status of " + core::to_string(*wire::value(peer)) + " refused: " + *err);
  }
  wire::adopt_status(mine, plant_.config, plant_.truth);
  publish_status();
}

// Said in our status: the manager sends us nothing before we hear it, nor
// hands a disc between us and a peer before our reports reach each other
// (mhm.idl EndpointMatch).
void Agent::handle(const Match& m) {
  wire::Matched& now = activity_.matched[m.participant];
  std::uint16_t& count = m.link == Link::CommandWriter  ? now.command_writers
                         : m.link == Link::ReportReader ? now.report_readers
                                                        : now.report_writers;
  count = static_cast<std::uint16_t>(std::max(0, count + m.change));
  if (now == wire::Matched{}) activity_.matched.erase(m.participant);
  publish_status();
}

void Agent::interlock(const core::Action& peer_action, bool on) {
  if (engages_carousel(peer_action))
    plant_.engaged_with_carousel[static_cast<std::size_t>(peer_action.agent.index)] = on;
  if (peer_action.kind == ActionKind::Rotate) plant_.carousel_rotating = on;
}

void Agent::start_next() {
  retry_at_.reset();
  while (!current_ && !pending_.empty()) {
    const core::Action a = pending_.front().action;
    const sim::Begun b = device_->begin(a, plant_);
    const auto now = Clock::now();
    if (!b.ok && device_->fault() != sim::Fault::Jam && now - pending_.front().received < kPeerGrace) {
      retry_at_ = now + kRetryPeriod;
      return;
    }
    pending_.pop_front();
    if (!b.ok) {
      log("refused " + std::string(core::to_string(a.kind)) + " " + std::to_string(a.id) + ": " + b.reason);
      ++activity_.actions_failed;
      publish_report(a, false, b.reason);
      publish_status();
      continue;
    }
    if (b.hangs) {
      log(std::string(core::to_string(a.kind)) + " " + std::to_string(a.id) + " hangs (injected): no report");
      continue;
    }
    current_ = InFlight{a, Clock::now() + scaled(b.duration)};
    activity_.current_action = a.id;
    publish_status();
  }
}

void Agent::finish_current() {
  const core::Action a = current_->action;
  current_.reset();
  activity_.current_action = 0;
  const auto failure = device_->end(a, plant_);
  if (failure) ++activity_.actions_failed;
  else ++activity_.actions_done;
  log(std::string(core::to_string(a.kind)) + " " + std::to_string(a.id) + (failure ? " failed: " + *failure : " done"));
  publish_report(a, !failure, failure.value_or(""));
  publish_status();
}

void Agent::arm_from(AgentSignals& signals) {
  const int f = signals.arm.exchange(0);
  if (f == 0) return;
  device_->inject(static_cast<sim::Fault>(f));
  log(std::string("fault armed: ") + fault_name(static_cast<sim::Fault>(f)));
  publish_status();
}

void Agent::publish_report(const core::Action& a, bool ok, const std::string& reason) {
  if (!report_writer_.write(wire::to_wire(a, core::ActionReport{a.id, a.agent, ok, reason})))
    log("report of action " + std::to_string(a.id) + " could not be written");
}

void Agent::publish_status(bool force) {
  wire::AgentActivity act = activity_;
  act.state = device_->fault() == sim::Fault::Jam ? wire::AgentState::Jammed
              : current_                         ? wire::AgentState::Busy
                                                 : wire::AgentState::Idle;
  const wire::AgentStatus s = wire::status_of(id_, plant_.truth, act);
  if (!force && last_status_ && s == *last_status_) return;
  if (!options_.state_file.empty() && !(last_saved_ && same_record(s, *last_saved_))) {
    if (save_state(options_.state_file, s)) last_saved_ = s;
    else log("state file " + options_.state_file + " could not be written");
  }
  if (!status_writer_.write(s)) log("status could not be written");
  last_status_ = s;
  status_written_ = Clock::now();
}

Clock::duration Agent::status_refresh() const { return options_.lease / 5; }

Clock::duration Agent::scaled(core::TimeUs duration) const {
  const double us = static_cast<double>(duration) / options_.time_scale;
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(us));
}

// One line per event, flushed: the launcher prefixes it with our name.
void Agent::log(const std::string& line) const { std::cout << line << std::endl; }

}  // namespace mhm::agents
