#pragma once
// Workloads: who comes to the library, when, for which disc, for how long,
// and how patient they are (DESIGN.md section 6). A workload file is YAML
// (sim/workloads/*.yaml, explained in docs/WORKLOADS.md), validated on load
// like the plant file: the file, the key and the problem, never a silent
// default.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/types.hpp"

namespace mhm::sim {

using core::DiscId;
using core::TimeUs;
using core::UserId;

// One generator type everywhere; samples are drawn with our own transforms
// (not std:: distributions), so a seed gives the same trace on any library.
using Rng = std::mt19937_64;
double uniform01(Rng& rng);  // in [0, 1)

struct Distribution {
  enum class Kind : std::uint8_t { Constant, Exponential, Uniform, LogNormal, Never };
  Kind kind{Kind::Constant};
  double value_s{0.0};  // Constant
  double mean_s{0.0};   // Exponential, LogNormal
  double min_s{0.0};    // Uniform
  double max_s{0.0};    // Uniform
  double sigma{0.0};    // LogNormal: sigma of the underlying normal
  // Never: infinitely long (a user who never gives up).
  TimeUs sample(Rng& rng) const;
  double mean() const;  // seconds; infinity for Never
};

struct PriorityClass {
  double factor{1.0};  // the user's priority factor (lower is served sooner)
  double share{1.0};   // fraction of users in this class
};

// Browsing hints: some requests are preceded by their user looking at a
// disc's page (mhm/hint). `accuracy` is the share of hints followed by a
// request for the hinted disc; a wrong hint names another disc, drawn from
// the same popularity.
struct HintModel {
  double share{0.0};                                      // of the requests, preceded by a hint
  Distribution lead{Distribution::Kind::Constant, 20.0};  // hint to request
  double accuracy{1.0};
};

struct Workload {
  std::string source{"<code>"};
  std::string name;
  std::string description;
  double rate_per_min{1.0};    // Poisson arrivals, overridable by --rate
  double zipf_exponent{0.8};   // popularity of the rank-r disc ~ 1 / r^exponent
  double drift_period_h{0.0};  // every period the favourites change (0: never)
  int drift_ranks{0};          // ... by rotating the ranking this many places
  Distribution listening{Distribution::Kind::Constant, 60.0};
  Distribution patience{Distribution::Kind::Never};
  std::vector<PriorityClass> priorities{PriorityClass{}};
  double over_requesting_share{0.0};  // share of arrivals that come from ...
  int over_requesting_users{0};       // ... this many over-requesting users
  std::optional<int> posts;           // overrides the plant's listening posts
  // A user who picks a disc in use picks again (a kiosk that greys out discs
  // in use) instead of being refused.
  bool resample_busy_discs{false};
  // The clientele: arrivals come from this many people (u0 .. uN-1, a new
  // visit by someone not already waiting or listening). Unset: every arrival
  // is a new person.
  std::optional<int> population;
  std::optional<HintModel> hints;  // unset: nobody browses before pressing play
};

struct WorkloadError {
  std::string file;
  std::string key;
  std::string problem;
  std::string message() const { return file + ": " + key + ": " + problem; }
};

std::variant<Workload, WorkloadError> load_workload(const std::string& path);
std::variant<Workload, WorkloadError> parse_workload(const std::string& yaml_text, const std::string& source_name);
// Checks a workload built in code; the same rules as the loader.
std::optional<WorkloadError> validate(const Workload& w);

// The plant a workload runs on: the workload's posts, when it sets them,
// replace the plant's (a shop counter has more headphones than the plant
// file's desks), for mhm_sim and for a launched plant alike. Validated
// again; the error says the posts came from the workload.
std::variant<core::PlantConfig, std::string> plant_for(core::PlantConfig plant, const Workload& w);

// Disc popularity: Zipf over a seeded random ranking of the discs, the
// ranking rotating by drift_ranks every drift_period_h.
class Popularity {
 public:
  Popularity(const Workload& w, int discs, std::uint64_t seed);
  DiscId draw(Rng& rng, TimeUs now) const;
  // Probability that a request at `now` is for disc d.
  double probability(DiscId d, TimeUs now) const;
  int discs() const { return static_cast<int>(ranking_.size()); }

 private:
  int shift(TimeUs now) const;
  std::vector<DiscId> ranking_;  // rank -> disc, before drift
  std::vector<int> rank_of_;     // disc -> rank, before drift
  std::vector<double> cdf_;      // over ranks
  TimeUs period_;
  int drift_ranks_;
};

struct Arrival {
  TimeUs at{0};
  UserId user;
  DiscId disc{core::kNoDisc};
  TimeUs listening{0};
  TimeUs patience{core::kNever};
  double priority{1.0};
  bool over_requesting{false};
};

// The arrivals one at a time, in time order, without end: a run of any
// length holds the next arrival, not its whole trace (mhm_loadgen may be
// asked for a year at a high time scale: millions of arrivals). The same
// (workload, discs, rate, seed) give the same sequence, whatever policy then
// serves it.
class ArrivalStream {
 public:
  ArrivalStream(Workload w, Popularity popularity, double rate_per_min, std::uint64_t seed);
  Arrival next();

 private:
  Workload workload_;
  Popularity popularity_;
  double mean_gap_s_;
  // Separate generators, so changing one model (say patience) does not move
  // the arrival times or discs of the others.
  Rng times_, choices_, durations_;
  double t_s_{0.0};         // the last arrival, seconds: gaps summed in double, as always
  std::uint64_t fresh_{0};  // new users so far (u0, u1, ...)
};

// A hint an arrival's user sends before the request (the user and post are
// the request's, known at the arrival).
struct HintArrival {
  TimeUs at{0};
  std::size_t arrival{0};  // index of the request it precedes
  DiscId disc{core::kNoDisc};
};

// The hints of a trace of arrivals, in time order. Drawn from a generator of
// their own, so a workload with hints has the very arrivals of the same
// workload without them (and mhm_sim --no-hints runs the same trace).
std::vector<HintArrival> generate_hints(const HintModel& model, const std::vector<Arrival>& arrivals,
                                        const Popularity& popularity, std::uint64_t seed);

// A hint comes at most this long before its request (longer leads drawn
// from an unbounded distribution are cut to it): a stream of arrivals needs
// to look only this far ahead for the hints that precede them.
inline constexpr double kMaxHintLeadS = 600.0;

// The arrivals and the hints that precede them, one at a time in time order,
// without end (mhm_loadgen): the same draws as generate_arrivals and
// generate_hints for the same arguments.
class HintedArrivalStream {
 public:
  HintedArrivalStream(Workload w, Popularity popularity, double rate_per_min, std::uint64_t seed);
  struct Item {
    bool hint{false};
    Arrival arrival;             // the request, or the one the hint precedes
    TimeUs at{0};                // the request's time, or the hint's
    DiscId disc{core::kNoDisc};  // the request's disc, or the hinted one
  };
  TimeUs next_at();
  Item next();

 private:
  void look_ahead(TimeUs until);
  std::optional<HintModel> model_;
  Popularity popularity_;
  ArrivalStream arrivals_;
  Rng rng_;
  std::size_t pulled_{0};
  std::deque<Arrival> ahead_;
  std::multimap<TimeUs, Item> hints_;
  TimeUs horizon_{-1};  // arrivals pulled up to here
};

// The arrivals of [0, horizon): the prefix of the ArrivalStream of the same
// arguments.
std::vector<Arrival> generate_arrivals(const Workload& w, const Popularity& popularity, double rate_per_min,
                                       TimeUs horizon, std::uint64_t seed);

}  // namespace mhm::sim
