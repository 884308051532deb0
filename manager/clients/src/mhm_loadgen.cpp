// mhm_loadgen: simulated users over DDS. Arrivals, discs, listening times,
// patience and priorities come from a workload (sim/workloads, the same
// generator mhm_sim uses), and so do the people (its population, its
// regulars: sim::Clientele) and the posts they sit at; every user is a real
// request to mhm_manager.
//   mhm_loadgen --rate R [--duration S] --seed N [--workload FILE] [--config FILE]
//               [--posts N] [--time-scale X] [--domain N] [--transport T] [--json]
// Times in the workload are plant times; with --time-scale X they pass X
// times faster (run the manager and the agents with the same X). --duration
// is wall seconds; without it the run lasts until SIGINT or SIGTERM, which
// end it as its duration would: no more requests, the users in flight cut
// off, the summary of what it saw. Waiting times are the manager's (accepted
// to playing). Arrivals are drawn one ahead as the run goes, so the first
// request comes within one inter-arrival time however long the run, and the
// memory held is that of the users in flight (and a fixed histogram of the
// waits), not of the whole trace.

#include <algorithm>
#include <cmath>
#include <csignal>
#include <deque>
#include <iostream>
#include <map>
#include <optional>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

#include "mhm/clients/load_setup.hpp"
#include "mhm/clients/manager_client.hpp"
#include "mhm/clients/wait_histogram.hpp"
#include "mhm/core/human_units.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/manager_dds/event_queue.hpp"
#include "mhm/sim/clientele.hpp"
#include "mhm/sim/workload.hpp"
#include "mhm/wire/cli.hpp"
#include "mhm/wire/signals.hpp"

namespace {

namespace core = mhm::core;
namespace sim = mhm::sim;
namespace wire = mhm::wire;
using mhm::clients::ManagerClient;
using Clock = std::chrono::steady_clock;
using core::TimeUs;

// Once the run ends, how long the cut-off users' cancels and stops, and
// their ends, may take in all: a manager gone already must not hold the
// summary for a timeout per user.
constexpr auto kFinishWall = std::chrono::seconds(5);

struct Options {
  wire::CommonOptions common;
  std::string role{"kiosk"};
  double rate_per_min{-1.0};
  std::optional<double> duration_s;  // none: until SIGINT or SIGTERM
  std::uint64_t seed{1};
  std::string workload;
  bool json{false};
  // Long enough for a manager's restart: an unanswered request is sent
  // again meanwhile (ManagerClient), and lost only if no manager answers.
  double timeout_s{30.0};
  Clock::duration timeout() const {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  }
};

// What the run does at a plant time, for a request: the user stops
// listening, or gives up waiting. (The next arrival is kept apart: there is
// one at a time.)
enum class Due : std::uint8_t { Stop, GiveUp };
struct Timed {
  Due what;
  std::uint64_t request;
};
using DueList = std::multimap<TimeUs, Timed>;

// A user of the run, from arrival to the end of their request.
struct Visit {
  sim::Arrival arrival;
  int post{-1};
  bool playing{false};
  bool gave_up{false};  // we cancelled it: patience ran out
  bool cut_off{false};  // we cancelled or stopped it: the run ended
  // Its entries in the due list, taken out as soon as they no longer apply
  // (patience once it plays, both once it ends), so the list holds the users
  // in flight and nothing of those gone.
  std::optional<DueList::iterator> give_up_due{}, stop_due{};
};

struct Tally {
  std::uint64_t requests{0}, accepted{0}, served{0}, done{0}, abandoned{0}, failed{0}, cut_off{0}, no_post{0};
  std::map<std::string, std::uint64_t> rejected;       // by reason code
  std::uint64_t hints{0};                              // sent (the workload's hints: section)
  std::map<std::string, std::uint64_t> hints_refused;  // by reason code
  mhm::clients::WaitHistogram waits;                   // of the served, plant seconds
  int stopped_by{0};                                   // the signal that ended the run; 0 when its duration did
};

// What the run's thread waits for: a request status (from a DDS thread) or
// a shutdown signal (from the signal thread).
struct Stop {
  int signal;
};
using Event = std::variant<wire::RequestStatus, Stop>;
using Events = mhm::manager_dds::EventQueue<Event>;

const char* signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal";
}

// What the run needs to know of the plant.
struct PlantSize {
  int discs{0};
  int posts{0};
  double default_priority{core::PlantConfig{}.users.default_priority};
};

class LoadGenerator {
 public:
  // `plant.posts`: the posts the listeners take (mhm::clients::load_posts).
  LoadGenerator(ManagerClient& client, Events& events, const Options& o, sim::Workload w, const PlantSize& plant)
      : client_(client),
        events_(events),
        options_(o),
        workload_(std::move(w)),
        popularity_(workload_, plant.discs, o.seed),
        clientele_(workload_, plant.default_priority),
        arrivals_(workload_, popularity_, o.rate_per_min > 0 ? o.rate_per_min : workload_.rate_per_min, o.seed) {
    for (int p = 0; p < plant.posts; ++p) free_posts_.push_back(p);
  }

  Tally run() {
    start_ = Clock::now();
    const TimeUs end = options_.duration_s ? plant(static_cast<TimeUs>(*options_.duration_s * 1e6)) : core::kNever;
    while (!tally_.stopped_by && now() < end) step(end);
    finish();
    return tally_;
  }

 private:
  TimeUs plant(TimeUs wall_us) const {
    return static_cast<TimeUs>(static_cast<double>(wall_us) * options_.common.time_scale);
  }
  TimeUs now() const {
    return plant(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start_).count());
  }
  Clock::time_point wall_at(TimeUs plant_t) const {
    return start_ +
           std::chrono::microseconds(static_cast<TimeUs>(static_cast<double>(plant_t) / options_.common.time_scale));
  }

  // Handles the statuses that came in, then whatever is due, until `limit`.
  void step(TimeUs limit) {
    const TimeUs next = std::min({limit, arrivals_.next_at(), due_.empty() ? limit : due_.begin()->first});
    if (auto e = events_.pop_until(wall_at(next))) {
      handle(*e);
      return;
    }
    // In time order; an arrival first when it ties with a request's due.
    // Only the arrivals before `limit` (the end of the run): the stream has
    // no end, and a generator that has fallen behind must still stop. Such
    // a generator also goes back to its events now and then, or it would
    // hear neither the statuses nor a signal.
    const auto back_to_events = Clock::now() + std::chrono::milliseconds(100);
    for (TimeUs t = now(); Clock::now() < back_to_events; t = now()) {
      const bool request_due = !due_.empty() && due_.begin()->first <= t;
      const TimeUs arrival_at = arrivals_.next_at();
      const bool arrival_due = arrival_at <= t && arrival_at < limit;
      if (arrival_due && (!request_due || arrival_at <= due_.begin()->first)) {
        const sim::HintedArrivalStream::Item item = arrivals_.next();
        if (item.hint)
          browse(item);
        else
          arrive(item.arrival);
      } else if (request_due) {
        const Timed d = due_.begin()->second;
        due_.erase(due_.begin());
        if (d.what == Due::Stop) stop(d.request);
        if (d.what == Due::GiveUp) give_up(d.request);
      } else {
        break;
      }
    }
  }

  void handle(const Event& e) {
    if (const auto* s = std::get_if<wire::RequestStatus>(&e)) return on_status(*s);
    const int sig = std::get<Stop>(e).signal;
    if (tally_.stopped_by) {
      second_signal_ = true;  // in finish(): give up waiting for the ends
      return;
    }
    tally_.stopped_by = sig;
    std::cerr << "mhm_loadgen: " << signal_name(sig) << ": stopping\n";
  }

  std::optional<wire::UserReply> call(const wire::UserRequest& r) { return call(r, options_.timeout()); }
  std::optional<wire::UserReply> call(const wire::UserRequest& r, Clock::duration timeout) {
    auto answer = client_.call(r, timeout);
    if (auto* reply = std::get_if<wire::UserReply>(&answer)) return *reply;
    std::cerr << "mhm_loadgen: " << std::get<mhm::clients::NoAnswer>(answer).what << "\n";
    return std::nullopt;
  }

  // The user of a coming request looks at a disc's page (mhm/hint), at the
  // post they will most likely take. The hint's user is the arrival's own
  // name: who of the clientele comes is settled at the arrival.
  void browse(const sim::HintedArrivalStream::Item& h) {
    ++tally_.hints;
    const int post = free_posts_.empty() ? 0 : free_posts_.front();
    auto answer = client_.call(mhm::clients::hint_of(h.arrival.user, post, h.disc), options_.timeout());
    if (auto* reply = std::get_if<wire::UserReply>(&answer); reply && !reply->ok())
      ++tally_.hints_refused[core::to_string(static_cast<core::RejectReason>(reply->code()))];
    else if (!reply)
      std::cerr << "mhm_loadgen: " << std::get<mhm::clients::NoAnswer>(answer).what << "\n";
  }

  void arrive(sim::Arrival a) {
    ++tally_.requests;
    if (free_posts_.empty()) {
      ++tally_.no_post;
      return;
    }
    const int post = free_posts_.front();
    const sim::Clientele::Person person = clientele_.who(a);
    a.user = person.user;
    if (person.set_priority) call(mhm::clients::priority_request(a.user, a.priority));
    auto reply = call(mhm::clients::play_request(a.user, post, a.disc));
    // A kiosk that greys out discs in use: the user picks another.
    for (int retry = 0; reply && !reply->ok() && workload_.resample_busy_discs && retry < 5 &&
                        reply->code() == static_cast<std::uint8_t>(core::RejectReason::DiscBusy);
         ++retry) {
      a.disc = popularity_.draw(rng_, now());
      reply = call(mhm::clients::play_request(a.user, post, a.disc));
    }
    if (!reply) return;
    if (!reply->ok()) {
      const auto reason = static_cast<core::RejectReason>(reply->code());
      ++tally_.rejected[core::to_string(reason)];
      // Someone else is at that post (another client's listener, or one of
      // ours whose end is still on its way): the next user takes another.
      if (reason == core::RejectReason::PostBusy) {
        free_posts_.pop_front();
        free_posts_.push_back(post);
      }
      return;
    }
    ++tally_.accepted;
    free_posts_.pop_front();
    clientele_.came(a.user);
    const std::uint64_t id = reply->request_id();
    Visit& v = visits_[id] = Visit{a, post};
    if (a.patience != core::kNever) v.give_up_due = due_.emplace(now() + a.patience, Timed{Due::GiveUp, id});
    if (auto seen = client_.status(id)) on_status(*seen);  // it may have raced the reply
  }

  void on_status(const wire::RequestStatus& s) {
    const auto state = static_cast<core::RequestState>(s.state());
    // Ours or anyone's, an ended request is of no more use to the client.
    // (A status racing the reply of our play is looked up in arrive(),
    // before the queued ones are handled here.)
    if (core::is_final(state)) client_.forget(s.id());
    const auto it = visits_.find(s.id());
    if (it == visits_.end()) return;
    Visit& v = it->second;
    if (state == core::RequestState::Playing && !v.playing) {
      v.playing = true;
      ++tally_.served;
      tally_.waits.add(core::to_seconds(s.playing_at_us() - s.accepted_at_us()));
      forget_due(v.give_up_due);
      v.stop_due = due_.emplace(now() + v.arrival.listening, Timed{Due::Stop, s.id()});
    }
    if (core::is_final(state)) end_visit(it, state);
  }

  void end_visit(std::map<std::uint64_t, Visit>::iterator it, core::RequestState state) {
    Visit& v = it->second;
    forget_due(v.give_up_due);
    forget_due(v.stop_due);
    if (v.cut_off) {
      ++tally_.cut_off;
    } else if (v.gave_up || state == core::RequestState::Abandoned) {
      ++tally_.abandoned;
    } else if (state == core::RequestState::Done) {
      ++tally_.done;
    } else {
      ++tally_.failed;
    }
    // To the back: the manager disconnects a post a little after the end.
    free_posts_.push_back(v.post);
    clientele_.left(v.arrival.user);
    visits_.erase(it);
  }

  // A due entry that will not be run (its request played or ended) leaves the list.
  void forget_due(std::optional<DueList::iterator>& entry) {
    if (entry) due_.erase(*entry);
    entry.reset();
  }

  // stop and give_up run after step took their entry out of the list.
  void stop(std::uint64_t id) {
    const auto it = visits_.find(id);
    if (it == visits_.end()) return;
    it->second.stop_due.reset();
    call(mhm::clients::stop_request(it->second.arrival.user));
  }

  void give_up(std::uint64_t id) {
    const auto it = visits_.find(id);
    if (it == visits_.end()) return;
    it->second.give_up_due.reset();
    if (it->second.playing) return;
    const auto reply = call(mhm::clients::cancel_request(id));
    // Refused as playing: the disc came as the user turned away, and its
    // status is on the way; the user listens after all.
    it->second.gave_up =
        !(reply && !reply->ok() && reply->code() == static_cast<std::uint8_t>(core::RejectReason::NotCancellable));
  }

  // The run is over (its duration, or a signal): waiting users leave,
  // listeners stop; their ends are awaited a little so the counts add up.
  // All of it within kFinishWall, less on a second signal; a user whose
  // end did not come is cut off all the same.
  void finish() {
    const auto deadline = Clock::now() + kFinishWall;
    for (auto& [id, v] : visits_) {
      v.cut_off = true;
      const auto left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) break;
      // By user, whether we saw it play or not: a stop ends a waiting
      // request as a cancel would, and one whose Playing status is still on
      // the way as a stop. A cancel would be refused for that one, and it
      // would play on, its post taken, with nobody left to stop it.
      call(mhm::clients::stop_request(v.arrival.user), std::min(left, options_.timeout()));
    }
    while (!visits_.empty() && !second_signal_ && Clock::now() < deadline) {
      if (auto e = events_.pop_until(std::min(deadline, Clock::now() + std::chrono::milliseconds(100)))) handle(*e);
    }
    tally_.cut_off += visits_.size();
  }

  ManagerClient& client_;
  Events& events_;
  Options options_;
  sim::Workload workload_;
  sim::Popularity popularity_;
  sim::Clientele clientele_;  // who the arrivals are, and who is here
  sim::Rng rng_{12345};
  sim::HintedArrivalStream arrivals_;  // with the workload's hints, if any
  DueList due_;                        // stops and give-ups of the users in flight
  std::deque<int> free_posts_;         // least recently freed first
  std::map<std::uint64_t, Visit> visits_;
  Clock::time_point start_;
  Tally tally_;
  bool second_signal_{false};
};

nlohmann::json summary(const Tally& t) {
  std::uint64_t rejected = 0;
  for (const auto& [reason, n] : t.rejected) rejected += n;
  return {{"requests", t.requests},
          {"accepted", t.accepted},
          {"served", t.served},
          {"done", t.done},
          {"abandoned", t.abandoned},
          {"rejected", rejected},
          {"rejected_by_reason", t.rejected},
          {"failed", t.failed},
          {"cut_off", t.cut_off},
          {"no_free_post", t.no_post},
          {"wait_mean_s", t.waits.mean_s()},
          {"wait_p50_s", t.waits.percentile(0.50)},
          {"wait_p99_s", t.waits.percentile(0.99)},
          {"wait_max_s", t.waits.max_s()},
          {"hints", t.hints},
          {"hints_refused", t.hints_refused},
          {"ended_by", t.stopped_by ? signal_name(t.stopped_by) : "duration"}};
}

// The JSON keeps full precision; a reader wants three digits.
std::string seconds_of(const nlohmann::json& s, const char* key) { return core::figure(s[key].get<double>()); }

void print_text(const nlohmann::json& s) {
  if (s["ended_by"] != "duration") std::cout << "mhm_loadgen: stopped by " << s["ended_by"].get<std::string>() << "\n";
  std::cout << "mhm_loadgen: requests " << s["requests"] << ", served " << s["served"] << ", abandoned "
            << s["abandoned"] << ", rejected " << s["rejected"];
  if (!s["rejected_by_reason"].empty()) std::cout << " " << s["rejected_by_reason"].dump();
  std::cout << ", failed " << s["failed"] << ", cut off at the end " << s["cut_off"] << ", no free post "
            << s["no_free_post"] << "\n"
            << "mhm_loadgen: wait mean " << seconds_of(s, "wait_mean_s") << " s, p50 " << seconds_of(s, "wait_p50_s")
            << " s, p99 " << seconds_of(s, "wait_p99_s") << " s, max " << seconds_of(s, "wait_max_s")
            << " s (plant time)\n";
}

// The plant's file, when given (--posts applied); no file is no error.
std::variant<std::optional<core::PlantConfig>, std::string> plant_file(const Options& o) {
  if (o.common.config.empty()) return std::optional<core::PlantConfig>{};
  auto cfg = wire::load_config(o.common);
  if (auto* err = std::get_if<std::string>(&cfg)) return *err;
  return std::optional<core::PlantConfig>(std::get<core::PlantConfig>(std::move(cfg)));
}

// The plant's discs and posts: from its file, else from the manager's snapshot.
std::optional<PlantSize> plant_size(ManagerClient& client, const std::optional<core::PlantConfig>& file,
                                    const Options& o) {
  if (file) return PlantSize{file->discs, file->posts, file->users.default_priority};
  const auto s = client.snapshot(o.timeout());
  if (!s) {
    std::cerr << "mhm_loadgen: no manager answered (no plant snapshot); give --config or check --domain\n";
    return std::nullopt;
  }
  // The default priority factor is not in the snapshot: the built-in one is
  // assumed (a plant file with another makes regulars of other arrivals).
  return PlantSize{static_cast<int>(s->disc_place().size()), static_cast<int>(s->posts())};
}

std::optional<sim::Workload> workload_of(const Options& o) {
  if (o.workload.empty()) return sim::Workload{};  // Poisson, Zipf 0.8, 60 s listening, patient users
  auto w = sim::load_workload(o.workload);
  if (auto* err = std::get_if<sim::WorkloadError>(&w)) {
    std::cerr << "mhm_loadgen: " << err->message() << "\n";
    return std::nullopt;
  }
  return std::get<sim::Workload>(w);
}

}  // namespace

static int loadgen_main(int argc, char** argv) {
  CLI::App app{"mhm_loadgen: simulated users over DDS"};
  Options o;
  wire::add_common_options(app, o.common, wire::kAllFlags, false);
  app.add_option("--rate", o.rate_per_min, "arrivals per (plant) minute; default: the workload's")
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", o.duration_s, "wall seconds; default: until SIGINT or SIGTERM")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", o.seed)->capture_default_str();
  app.add_option("--workload", o.workload, "sim/workloads/*.yaml; default: Poisson, Zipf 0.8, 60 s listening")
      ->check(CLI::ExistingFile);
  app.add_option("--timeout", o.timeout_s, "seconds to wait for each answer")->check(CLI::PositiveNumber);
  app.add_flag("--json", o.json, "print the summary as JSON");
  app.add_option("--role", o.role, "its users ask as a kiosk's or an operator's (with --security: that identity)")
      ->check(CLI::IsMember({"kiosk", "operator"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const auto workload = workload_of(o);
  if (!workload) return 2;
  const auto file = plant_file(o);
  if (const auto* err = std::get_if<std::string>(&file)) {
    std::cerr << "mhm_loadgen: " << *err << "\n";
    return 2;
  }
  // Statuses and signals meet on one queue, which outlives both sources.
  Events events;
  // Before the participant: its threads inherit the blocked signals. A
  // signal before the run starts ends it at once, with its (empty) summary.
  wire::ShutdownSignals signals;
  signals.on_signal([&events](int sig) { events.push(Stop{sig}); });
  auto made =
      ManagerClient::create(wire::node_options(o.common, "mhm_loadgen", o.role), *mhm::manager_dds::parse_role(o.role));
  if (const auto* err = std::get_if<wire::NodeError>(&made)) {
    std::cerr << "mhm_loadgen: " << err->message << "\n";
    return 3;
  }
  ManagerClient& client = *std::get<std::unique_ptr<ManagerClient>>(made);
  client.on_status([&events](const wire::RequestStatus& s) { events.push(s); });
  auto size = plant_size(client, std::get<std::optional<core::PlantConfig>>(file), o);
  if (!size) return 3;
  const auto posts = mhm::clients::load_posts(size->posts, *workload);
  if (const auto* err = std::get_if<std::string>(&posts)) {
    std::cerr << "mhm_loadgen: " << *err << "\n";
    return 2;
  }
  size->posts = std::get<int>(posts);
  LoadGenerator generator(client, events, o, *workload, *size);
  const auto s = summary(generator.run());
  if (o.json) {
    std::cout << s.dump() << "\n";
  } else {
    print_text(s);
  }
  return 0;
}

// The client's participant is not deleted (mhm/wire/node.hpp, exit_process).
int main(int argc, char** argv) {
  mhm::wire::keep_participants_to_exit();
  mhm::wire::exit_process(loadgen_main(argc, argv));
}
