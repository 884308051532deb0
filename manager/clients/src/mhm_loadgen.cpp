// mhm_loadgen: simulated users over DDS. Arrivals, discs, listening times,
// patience and priorities come from a workload (sim/workloads, the same
// generator mhm_sim uses); every user is a real request to mhm_manager.
//   mhm_loadgen --rate R --duration S --seed N [--workload FILE] [--config FILE]
//               [--time-scale X] [--domain N] [--transport T] [--json]
// Times in the workload are plant times; with --time-scale X they pass X
// times faster (run the manager and the agents with the same X). --duration
// is wall seconds. Waiting times are the manager's (accepted to playing).
// Arrivals are drawn one ahead as the run goes, so the first request comes
// within one inter-arrival time however long the run, and the memory held is
// that of the users in flight, not of the whole trace.

#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <map>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "mhm/clients/manager_client.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/manager_dds/event_queue.hpp"
#include "mhm/sim/workload.hpp"
#include "mhm/wire/cli.hpp"

namespace {

namespace core = mhm::core;
namespace sim = mhm::sim;
namespace wire = mhm::wire;
using mhm::clients::ManagerClient;
using Clock = std::chrono::steady_clock;
using core::TimeUs;

struct Options {
  wire::CommonOptions common;
  double rate_per_min{-1.0};
  double duration_s{60.0};
  std::uint64_t seed{1};
  std::string workload;
  bool json{false};
  double timeout_s{5.0};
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
  bool gave_up{false};   // we cancelled it: patience ran out
  bool cut_off{false};   // we cancelled or stopped it: the run ended
  // Its entries in the due list, taken out as soon as they no longer apply
  // (patience once it plays, both once it ends), so the list holds the users
  // in flight and nothing of those gone.
  std::optional<DueList::iterator> give_up_due{}, stop_due{};
};

struct Tally {
  std::uint64_t requests{0}, accepted{0}, served{0}, done{0}, abandoned{0}, failed{0}, cut_off{0}, no_post{0};
  std::map<std::string, std::uint64_t> rejected;  // by reason code
  std::vector<double> waits_s;
};

class LoadGenerator {
 public:
  LoadGenerator(ManagerClient& client, const Options& o, sim::Workload w, int discs, int posts)
      : client_(client),
        options_(o),
        workload_(std::move(w)),
        popularity_(workload_, discs, o.seed),
        posts_(posts),
        arrivals_(workload_, popularity_, o.rate_per_min > 0 ? o.rate_per_min : workload_.rate_per_min, o.seed),
        next_arrival_(arrivals_.next()) {
    for (int p = 0; p < posts_; ++p) free_posts_.push_back(p);
    client_.on_status([this](const wire::RequestStatus& s) { statuses_.push(s); });
  }

  Tally run() {
    start_ = Clock::now();
    const TimeUs end = plant(static_cast<TimeUs>(options_.duration_s * 1e6));
    while (now() < end) step(end);
    finish();
    return tally_;
  }

 private:
  TimeUs plant(TimeUs wall_us) const { return static_cast<TimeUs>(static_cast<double>(wall_us) * options_.common.time_scale); }
  TimeUs now() const {
    return plant(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start_).count());
  }
  Clock::time_point wall_at(TimeUs plant_t) const {
    return start_ + std::chrono::microseconds(static_cast<TimeUs>(static_cast<double>(plant_t) / options_.common.time_scale));
  }

  // Handles the statuses that came in, then whatever is due, until `limit`.
  void step(TimeUs limit) {
    const TimeUs next = std::min({limit, next_arrival_.at, due_.empty() ? limit : due_.begin()->first});
    if (auto s = statuses_.pop_until(wall_at(next))) {
      on_status(*s);
      return;
    }
    // In time order; an arrival first when it ties with a request's due.
    // Only the arrivals before `limit` (the end of the run): the stream has
    // no end, and a generator that has fallen behind must still stop.
    for (TimeUs t = now();; t = now()) {
      const bool request_due = !due_.empty() && due_.begin()->first <= t;
      const bool arrival_due = next_arrival_.at <= t && next_arrival_.at < limit;
      if (arrival_due && (!request_due || next_arrival_.at <= due_.begin()->first)) {
        arrive(std::exchange(next_arrival_, arrivals_.next()));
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

  std::optional<wire::UserReply> call(const wire::UserRequest& r) {
    auto answer = client_.call(r, std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.timeout_s)));
    if (auto* reply = std::get_if<wire::UserReply>(&answer)) return *reply;
    std::cerr << "mhm_loadgen: " << std::get<mhm::clients::NoAnswer>(answer).what << "\n";
    return std::nullopt;
  }

  void arrive(sim::Arrival a) {
    ++tally_.requests;
    if (free_posts_.empty()) {
      ++tally_.no_post;
      return;
    }
    const int post = free_posts_.front();
    if (a.priority != 1.0) call(mhm::clients::priority_request(a.user, a.priority));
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
      ++tally_.rejected[core::to_string(static_cast<core::RejectReason>(reply->code()))];
      return;
    }
    ++tally_.accepted;
    free_posts_.pop_front();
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
      tally_.waits_s.push_back(core::to_seconds(s.playing_at_us() - s.accepted_at_us()));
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
    it->second.gave_up = true;
    call(mhm::clients::cancel_request(id));
  }

  // The run is over: waiting users leave, listeners stop; their ends are
  // awaited a little so the counts add up.
  void finish() {
    for (auto& [id, v] : visits_) {
      v.cut_off = true;
      call(v.playing ? mhm::clients::stop_request(v.arrival.user) : mhm::clients::cancel_request(id));
    }
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (!visits_.empty() && Clock::now() < deadline) {
      if (auto s = statuses_.pop_until(Clock::now() + std::chrono::milliseconds(100))) on_status(*s);
    }
  }

  ManagerClient& client_;
  Options options_;
  sim::Workload workload_;
  sim::Popularity popularity_;
  int posts_;
  sim::Rng rng_{12345};
  sim::ArrivalStream arrivals_;
  sim::Arrival next_arrival_;  // the one look-ahead
  DueList due_;                // stops and give-ups of the users in flight
  std::deque<int> free_posts_;  // least recently freed first
  std::map<std::uint64_t, Visit> visits_;
  mhm::manager_dds::EventQueue<wire::RequestStatus> statuses_;
  Clock::time_point start_;
  Tally tally_;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

nlohmann::json summary(const Tally& t) {
  std::uint64_t rejected = 0;
  for (const auto& [reason, n] : t.rejected) rejected += n;
  return {{"requests", t.requests}, {"accepted", t.accepted},   {"served", t.served},
          {"done", t.done},         {"abandoned", t.abandoned}, {"rejected", rejected},
          {"rejected_by_reason", t.rejected}, {"failed", t.failed}, {"cut_off", t.cut_off},
          {"no_free_post", t.no_post},        {"wait_mean_s", mean(t.waits_s)},
          {"wait_p50_s", percentile(t.waits_s, 0.50)}, {"wait_p99_s", percentile(t.waits_s, 0.99)},
          {"wait_max_s", percentile(t.waits_s, 1.0)}};
}

void print_text(const nlohmann::json& s) {
  std::cout << "mhm_loadgen: requests " << s["requests"] << ", served " << s["served"] << ", abandoned "
            << s["abandoned"] << ", rejected " << s["rejected"];
  if (!s["rejected_by_reason"].empty()) std::cout << " " << s["rejected_by_reason"].dump();
  std::cout << ", failed " << s["failed"] << ", cut off at the end " << s["cut_off"] << ", no free post "
            << s["no_free_post"] << "\n"
            << "mhm_loadgen: wait mean " << s["wait_mean_s"].get<double>() << " s, p50 "
            << s["wait_p50_s"].get<double>() << " s, p99 " << s["wait_p99_s"].get<double>() << " s, max "
            << s["wait_max_s"].get<double>() << " s (plant time)\n";
}

// The plant's discs and posts: from --config, else from the manager's snapshot.
std::optional<std::pair<int, int>> plant_size(ManagerClient& client, const Options& o) {
  if (!o.common.config.empty()) {
    auto cfg = wire::load_config(o.common);
    if (auto* err = std::get_if<std::string>(&cfg)) {
      std::cerr << "mhm_loadgen: " << *err << "\n";
      return std::nullopt;
    }
    const auto& c = std::get<core::PlantConfig>(cfg);
    return std::pair{c.discs, c.posts};
  }
  const auto s = client.snapshot(std::chrono::seconds(static_cast<int>(o.timeout_s)));
  if (!s) {
    std::cerr << "mhm_loadgen: no manager answered (no plant snapshot); give --config or check --domain\n";
    return std::nullopt;
  }
  return std::pair{static_cast<int>(s->disc_place().size()), core::PlantConfig{}.posts};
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

int main(int argc, char** argv) {
  CLI::App app{"mhm_loadgen: simulated users over DDS"};
  Options o;
  wire::add_common_options(app, o.common, wire::kAllFlags, false);
  app.add_option("--rate", o.rate_per_min, "arrivals per (plant) minute; default: the workload's")->check(CLI::PositiveNumber);
  app.add_option("--duration", o.duration_s, "wall seconds")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--seed", o.seed)->capture_default_str();
  app.add_option("--workload", o.workload, "sim/workloads/*.yaml; default: Poisson, Zipf 0.8, 60 s listening")
      ->check(CLI::ExistingFile);
  app.add_option("--timeout", o.timeout_s, "seconds to wait for each answer")->check(CLI::PositiveNumber);
  app.add_flag("--json", o.json, "print the summary as JSON");
  CLI11_PARSE(app, argc, argv);

  const auto workload = workload_of(o);
  if (!workload) return 2;
  auto made = ManagerClient::create(wire::node_options(o.common, "mhm_loadgen"));
  if (const auto* err = std::get_if<wire::NodeError>(&made)) {
    std::cerr << "mhm_loadgen: " << err->message << "\n";
    return 3;
  }
  ManagerClient& client = *std::get<std::unique_ptr<ManagerClient>>(made);
  const auto size = plant_size(client, o);
  if (!size) return 3;
  LoadGenerator generator(client, o, *workload, size->first, size->second);
  const auto s = summary(generator.run());
  if (o.json) {
    std::cout << s.dump() << "\n";
  } else {
    print_text(s);
  }
  return 0;
}
