#include "mhm/sim/workload.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace mhm::sim {
namespace {

const char* kMinimal = R"(
name: t
rate_per_min: 6
listening: {distribution: constant, value_s: 30}
patience: {distribution: never}
)";

Workload parsed(const std::string& text) {
  auto r = parse_workload(text, "t.yaml");
  if (auto* e = std::get_if<WorkloadError>(&r)) ADD_FAILURE() << e->message();
  return std::get<Workload>(r);
}

WorkloadError refused(const std::string& text) {
  auto r = parse_workload(text, "t.yaml");
  EXPECT_TRUE(std::holds_alternative<WorkloadError>(r)) << "accepted:\n" << text;
  return std::holds_alternative<WorkloadError>(r) ? std::get<WorkloadError>(r) : WorkloadError{};
}

TEST(Workload, ShippedWorkloadsLoad) {
  for (const char* name : {"kiosk", "library", "kiosk_hints"}) {
    auto r = load_workload(std::string(MHM_WORKLOADS_DIR) + "/" + name + ".yaml");
    ASSERT_TRUE(std::holds_alternative<Workload>(r)) << std::get<WorkloadError>(r).message();
    const auto& w = std::get<Workload>(r);
    EXPECT_EQ(w.name, name);
    EXPECT_EQ(validate(w), std::nullopt);
  }
}

TEST(Workload, MinimalFileTakesDocumentedDefaults) {
  const Workload w = parsed(kMinimal);
  EXPECT_DOUBLE_EQ(w.zipf_exponent, 0.8);
  EXPECT_EQ(w.patience.kind, Distribution::Kind::Never);
  ASSERT_EQ(w.priorities.size(), 1u);
  EXPECT_FALSE(w.posts.has_value());
}

TEST(Workload, RefusalsNameFileKeyAndProblem) {
  struct Case {
    std::string text, key, problem;
  };
  const std::string base =
      "name: t\nlistening: {distribution: constant, value_s: 30}\npatience: {distribution: never}\n";
  const std::vector<Case> cases = {
      {base + "rate_per_min: 6\nbogus: 1\n", "bogus", "unknown key"},
      {base, "rate_per_min", "missing"},
      {base + "rate_per_min: -2\n", "rate_per_min", "must be positive"},
      {base + "rate_per_min: fast\n", "rate_per_min", "must be a number"},
      {"name: t\nrate_per_min: 1\npatience: {distribution: never}\n", "listening", "missing"},
      {"name: t\nrate_per_min: 1\nlistening: {distribution: never}\npatience: {distribution: never}\n",
       "listening.distribution", "unknown distribution"},
      {"name: t\nrate_per_min: 1\nlistening: {distribution: uniform, min_s: 5, max_s: 2}\n"
       "patience: {distribution: never}\n",
       "listening.max_s", "below min_s"},
      {base + "rate_per_min: 1\npriorities: [{factor: 1, share: 0.5}]\n", "priorities", "add up"},
      {base + "rate_per_min: 1\npopularity: {zipf_exponent: 1, drift_ranks: 3}\n", "popularity", "go together"},
      {base + "rate_per_min: 1\nover_requesting: {share: 0.1, users: 0}\n", "over_requesting.users", "at least 1"},
      {base + "rate_per_min: 1\nposts: 0\n", "posts", "at least 1"},
      {base + "rate_per_min: 1\npopulation: 0\n", "population", "at least 1"},
      {base + "rate_per_min: 1\nresample_busy_discs: maybe\n", "resample_busy_discs", "boolean"},
      {base + "rate_per_min: [1\n", "<yaml>", ""},
  };
  for (const auto& c : cases) {
    const WorkloadError e = refused(c.text);
    EXPECT_EQ(e.file, "t.yaml");
    EXPECT_EQ(e.key, c.key) << c.text;
    EXPECT_NE(e.problem.find(c.problem), std::string::npos) << e.message();
  }
  const auto missing = load_workload("/nonexistent/w.yaml");
  ASSERT_TRUE(std::holds_alternative<WorkloadError>(missing));
  EXPECT_EQ(std::get<WorkloadError>(missing).key, "<file>");
}

TEST(Distribution, SampleMeansMatch) {
  Rng rng(7);
  const std::vector<Distribution> ds = {
      {Distribution::Kind::Exponential, 0, 20.0},
      {Distribution::Kind::Uniform, 0, 0, 10.0, 20.0},
      {Distribution::Kind::LogNormal, 0, 100.0, 0, 0, 0.5},
  };
  for (const auto& d : ds) {
    double sum = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) sum += core::to_seconds(d.sample(rng));
    EXPECT_NEAR(sum / n, d.mean(), 0.01 * d.mean());
  }
  EXPECT_EQ(Distribution{Distribution::Kind::Never}.sample(rng), core::kNever);
}

TEST(Popularity, IsZipfAndSumsToOne) {
  Workload w = parsed(kMinimal);
  Popularity pop(w, 480, 1);
  double total = 0.0;
  for (int d = 0; d < 480; ++d) total += pop.probability(d, 0);
  EXPECT_NEAR(total, 1.0, 1e-9);
  // Draws follow probability(): the favourite's empirical share.
  DiscId favourite = 0;
  for (int d = 0; d < 480; ++d)
    if (pop.probability(d, 0) > pop.probability(favourite, 0)) favourite = d;
  Rng rng(3);
  int hits = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) hits += pop.draw(rng, 0) == favourite;
  EXPECT_NEAR(static_cast<double>(hits) / n, pop.probability(favourite, 0), 0.004);
  // Zipf: rank 1 against rank 2 is 2^0.8.
  std::vector<double> p;
  for (int d = 0; d < 480; ++d) p.push_back(pop.probability(d, 0));
  std::sort(p.rbegin(), p.rend());
  EXPECT_NEAR(p[0] / p[1], std::pow(2.0, 0.8), 1e-9);
}

TEST(Popularity, DriftChangesTheFavourites) {
  Workload w = parsed(kMinimal);
  w.drift_period_h = 1.0;
  w.drift_ranks = 10;
  Popularity pop(w, 480, 1);
  const auto favourite = [&](TimeUs t) {
    DiscId best = 0;
    for (int d = 0; d < 480; ++d)
      if (pop.probability(d, t) > pop.probability(best, t)) best = d;
    return best;
  };
  const TimeUs hour = 3600 * core::kUsPerSecond;
  EXPECT_EQ(favourite(0), favourite(hour - 1));
  EXPECT_NE(favourite(0), favourite(hour));
}

TEST(Arrivals, PoissonAtTheRateAndReproducible) {
  Workload w = parsed(kMinimal);
  w.over_requesting_share = 0.1;
  w.over_requesting_users = 2;
  Popularity pop(w, 480, 5);
  const TimeUs horizon = 100 * 3600 * core::kUsPerSecond;
  const auto a = generate_arrivals(w, pop, 6.0, horizon, 42);
  const auto b = generate_arrivals(w, pop, 6.0, horizon, 42);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].at, b[i].at);
    EXPECT_EQ(a[i].disc, b[i].disc);
    EXPECT_EQ(a[i].user, b[i].user);
  }
  const double expected = 6.0 * 60 * 100;  // 36000, sd 190
  EXPECT_NEAR(static_cast<double>(a.size()), expected, 4 * std::sqrt(expected));
  // Exponential gaps: the share of gaps above the mean is exp(-1).
  int long_gaps = 0;
  std::map<std::string, int> per_user;
  for (std::size_t i = 1; i < a.size(); ++i) long_gaps += (a[i].at - a[i - 1].at) > 10 * core::kUsPerSecond;
  for (const auto& x : a) per_user[x.user] += x.over_requesting;
  EXPECT_NEAR(static_cast<double>(long_gaps) / static_cast<double>(a.size()), std::exp(-1.0), 0.01);
  EXPECT_NEAR(per_user["greedy0"] + per_user["greedy1"], 0.1 * expected, 0.01 * expected);
  EXPECT_NE(generate_arrivals(w, pop, 6.0, horizon, 43)[0].at, a[0].at);
}

Workload kiosk() {
  auto r = load_workload(std::string(MHM_WORKLOADS_DIR) + "/kiosk.yaml");
  if (auto* e = std::get_if<WorkloadError>(&r)) ADD_FAILURE() << e->message();
  return std::get<Workload>(r);
}

// FNV-1a over every field of the arrivals, to pin a long trace in one number.
std::uint64_t fingerprint(const std::vector<Arrival>& arrivals) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&h](std::uint64_t x) {
    for (int i = 0; i < 8; ++i) {
      h ^= (x >> (8 * i)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  for (const auto& a : arrivals) {
    mix(static_cast<std::uint64_t>(a.at));
    mix(static_cast<std::uint64_t>(a.disc));
    mix(static_cast<std::uint64_t>(a.listening));
    mix(static_cast<std::uint64_t>(a.patience));
    mix(static_cast<std::uint64_t>(a.priority * 1000));
    mix(static_cast<std::uint64_t>(a.over_requesting));
    for (const char c : a.user) mix(static_cast<unsigned char>(c));
  }
  return h;
}

std::vector<Arrival> first(ArrivalStream& stream, std::size_t n) {
  std::vector<Arrival> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(stream.next());
  return out;
}

// mhm_loadgen draws its arrivals lazily; a seed must still give the trace it
// gave when the whole trace was drawn up front. These are the first arrivals
// of kiosk.yaml (480 discs, 20/min, seed 3) as the eager generator of commit
// 5080480 drew them: the uniform listening, lognormal patience, priority
// classes, over-requesting users and drifting popularity all draw from the
// generators, so any change in what is drawn, or in what order, shows.
TEST(Arrivals, StreamDrawsTheTraceTheEagerGeneratorDrew) {
  const Workload w = kiosk();
  ArrivalStream stream(w, Popularity(w, 480, 3), 20.0, 3);
  const auto a = first(stream, 2000);
  struct Expected {
    TimeUs at;
    const char* user;
    DiscId disc;
    TimeUs listening, patience;
  };
  const Expected expected[] = {{2827021, "u0", 477, 17827144, 152530796},
                               {4380077, "u1", 324, 17501223, 410003414},
                               {4436233, "u2", 393, 16682371, 232440915},
                               {5829573, "u3", 45, 15003390, 338993106}};
  for (std::size_t i = 0; i < std::size(expected); ++i) {
    EXPECT_EQ(a[i].at, expected[i].at) << i;
    EXPECT_EQ(a[i].user, expected[i].user) << i;
    EXPECT_EQ(a[i].disc, expected[i].disc) << i;
    EXPECT_EQ(a[i].listening, expected[i].listening) << i;
    EXPECT_EQ(a[i].patience, expected[i].patience) << i;
  }
  EXPECT_EQ(std::count_if(a.begin(), a.end(), [](const Arrival& x) { return x.over_requesting; }), 46);
  EXPECT_EQ(std::count_if(a.begin(), a.end(), [](const Arrival& x) { return x.priority != 1.0; }), 204);
  EXPECT_EQ(fingerprint(a), 0xf1cdaf77f4dfd955ULL);
}

// What mhm_sim runs (the eager trace of a horizon) and what mhm_loadgen
// runs (the stream) are the same arrivals.
TEST(Arrivals, EagerTraceIsThePrefixOfTheStream) {
  const Workload w = kiosk();
  const Popularity pop(w, 480, 9);
  const TimeUs horizon = 3 * 3600 * core::kUsPerSecond;
  const auto eager = generate_arrivals(w, pop, 20.0, horizon, 9);
  ASSERT_GT(eager.size(), 3000u);
  ArrivalStream stream(w, pop, 20.0, 9);
  const auto lazy = first(stream, eager.size());
  EXPECT_EQ(fingerprint(lazy), fingerprint(eager));
  EXPECT_EQ(lazy.back().user, eager.back().user);
  EXPECT_GE(stream.next().at, horizon) << "the eager trace stopped early";
}

// The stream has no horizon: a year of arrivals is as cheap per arrival as
// the first hour, and stays in time order.
TEST(Arrivals, StreamGoesOnInTimeOrder) {
  const Workload w = parsed(kMinimal);
  ArrivalStream stream(w, Popularity(w, 480, 1), 1.0, 1);
  TimeUs last = 0;
  const TimeUs year = 365LL * 24 * 3600 * core::kUsPerSecond;
  // 1/min for a year: about 525600 arrivals, drawn one at a time.
  std::size_t n = 0;
  for (; last < year; ++n) {
    const Arrival a = stream.next();
    ASSERT_GE(a.at, last);
    last = a.at;
  }
  EXPECT_NEAR(static_cast<double>(n), 525600.0, 4 * std::sqrt(525600.0));
}

TEST(Hints, SectionIsReadAndCheckedLikeTheRest) {
  const std::string base = std::string(kMinimal);
  const Workload w =
      parsed(base + "hints: {share: 0.5, lead: {distribution: uniform, min_s: 15, max_s: 25}, accuracy: 0.8}\n");
  ASSERT_TRUE(w.hints.has_value());
  EXPECT_DOUBLE_EQ(w.hints->share, 0.5);
  EXPECT_DOUBLE_EQ(w.hints->accuracy, 0.8);
  EXPECT_DOUBLE_EQ(w.hints->lead.mean(), 20.0);
  EXPECT_FALSE(parsed(kMinimal).hints.has_value());
  const auto share = refused(base + "hints: {share: 1.5, lead: {distribution: constant, value_s: 20}, accuracy: 1}\n");
  EXPECT_EQ(share.key, "hints.share");
  const auto accuracy =
      refused(base + "hints: {share: 0.5, lead: {distribution: constant, value_s: 20}, accuracy: 2}\n");
  EXPECT_EQ(accuracy.key, "hints.accuracy");
  const auto lead = refused(base + "hints: {share: 0.5, accuracy: 1}\n");
  EXPECT_EQ(lead.key, "hints.lead");
  const auto unknown =
      refused(base + "hints: {share: 0.5, lead: {distribution: constant, value_s: 20}, accuracy: 1, when: 3}\n");
  EXPECT_EQ(unknown.key, "hints.when");
}

// The hints of a trace: the share and accuracy asked for, each before its
// request by the lead; and drawn apart, so the arrivals are those of the
// same workload without hints (mhm_sim --no-hints runs the same trace).
TEST(Hints, AreDrawnAsAskedAndLeaveTheArrivalsAlone) {
  Workload w = parsed(std::string(kMinimal) +
                      "hints: {share: 0.5, lead: {distribution: uniform, min_s: 15, max_s: 25}, accuracy: 0.8}\n");
  Workload plain = w;
  plain.hints.reset();
  const Popularity pop(w, 480, 4);
  const TimeUs horizon = 48LL * 3600 * core::kUsPerSecond;
  const auto arrivals = generate_arrivals(w, pop, 6.0, horizon, 4);
  EXPECT_EQ(fingerprint(arrivals), fingerprint(generate_arrivals(plain, pop, 6.0, horizon, 4)));
  const auto hints = generate_hints(*w.hints, arrivals, pop, 4);
  const double n = static_cast<double>(arrivals.size());
  EXPECT_NEAR(static_cast<double>(hints.size()) / n, 0.5, 4 * std::sqrt(0.25 / n));
  std::size_t right = 0;
  for (const HintArrival& h : hints) {
    const Arrival& a = arrivals[h.arrival];
    const double lead_s = core::to_seconds(a.at - h.at);
    if (h.at > 0) {  // a hint is not before the run's start
      EXPECT_GE(lead_s, 15.0 - 1e-6);
    }
    EXPECT_LE(lead_s, 25.0 + 1e-6);
    right += h.disc == a.disc;
  }
  const double k = static_cast<double>(hints.size());
  EXPECT_NEAR(static_cast<double>(right) / k, 0.8, 4 * std::sqrt(0.16 / k));
  EXPECT_TRUE(std::is_sorted(hints.begin(), hints.end(),
                             [](const HintArrival& x, const HintArrival& y) { return x.at < y.at; }));
}

// mhm_loadgen's stream of arrivals and hints: the requests and the hints
// mhm_sim draws, merged in time order.
TEST(Hints, StreamMergesTheHintsMhmSimDraws) {
  Workload w = parsed(std::string(kMinimal) +
                      "hints: {share: 0.5, lead: {distribution: uniform, min_s: 15, max_s: 25}, accuracy: 0.8}\n");
  const Popularity pop(w, 480, 7);
  const TimeUs horizon = 6LL * 3600 * core::kUsPerSecond;
  const auto arrivals = generate_arrivals(w, pop, 6.0, horizon, 7);
  const auto hints = generate_hints(*w.hints, arrivals, pop, 7);
  HintedArrivalStream stream(w, pop, 6.0, 7);
  std::size_t ai = 0, hi = 0;
  TimeUs last = 0;
  while (ai < arrivals.size()) {
    const auto item = stream.next();
    ASSERT_GE(item.at, last);
    last = item.at;
    if (item.hint && item.arrival.at >= horizon) continue;  // for a request past the eager trace
    if (item.hint) {
      ASSERT_LT(hi, hints.size());
      EXPECT_EQ(item.at, hints[hi].at);
      EXPECT_EQ(item.disc, hints[hi].disc);
      EXPECT_EQ(item.arrival.at, arrivals[hints[hi].arrival].at);
      ++hi;
    } else {
      EXPECT_EQ(item.arrival.at, arrivals[ai].at);
      EXPECT_EQ(item.disc, arrivals[ai].disc);
      ++ai;
    }
  }
  EXPECT_EQ(hi, hints.size());
}

}  // namespace
}  // namespace mhm::sim
