#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mhm/sim/workload.hpp"

namespace mhm::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;

double standard_normal(Rng& rng) {
  // Box-Muller; 1 - u keeps the logarithm finite.
  const double u = 1.0 - uniform01(rng);
  const double v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v);
}

double exponential(Rng& rng, double mean) { return -mean * std::log(1.0 - uniform01(rng)); }
}  // namespace

double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

TimeUs Distribution::sample(Rng& rng) const {
  switch (kind) {
    case Kind::Constant:
      return core::from_seconds(value_s);
    case Kind::Exponential:
      return core::from_seconds(exponential(rng, mean_s));
    case Kind::Uniform:
      return core::from_seconds(min_s + (max_s - min_s) * uniform01(rng));
    case Kind::LogNormal: {
      // mean = exp(mu + sigma^2 / 2)
      const double mu = std::log(mean_s) - 0.5 * sigma * sigma;
      return core::from_seconds(std::exp(mu + sigma * standard_normal(rng)));
    }
    case Kind::Never:
      return core::kNever;
  }
  return core::kNever;
}

double Distribution::mean() const {
  switch (kind) {
    case Kind::Constant:
      return value_s;
    case Kind::Exponential:
    case Kind::LogNormal:
      return mean_s;
    case Kind::Uniform:
      return 0.5 * (min_s + max_s);
    case Kind::Never:
      return std::numeric_limits<double>::infinity();
  }
  return 0.0;
}

Popularity::Popularity(const Workload& w, int discs, std::uint64_t seed)
    : period_(core::from_seconds(w.drift_period_h * 3600.0)), drift_ranks_(w.drift_ranks) {
  if (discs <= 0) throw std::invalid_argument("Popularity over no discs");
  ranking_.resize(static_cast<std::size_t>(discs));
  for (int d = 0; d < discs; ++d) ranking_[static_cast<std::size_t>(d)] = d;
  // Fisher-Yates with our own uniform: the favourites are scattered over the
  // library, not the factory's first shelves.
  Rng rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (std::size_t i = ranking_.size() - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(i + 1));
    std::swap(ranking_[i], ranking_[std::min(j, i)]);
  }
  rank_of_.resize(ranking_.size());
  for (std::size_t r = 0; r < ranking_.size(); ++r)
    rank_of_[static_cast<std::size_t>(ranking_[r])] = static_cast<int>(r);
  double total = 0.0;
  for (int r = 1; r <= discs; ++r) {
    total += std::pow(static_cast<double>(r), -w.zipf_exponent);
    cdf_.push_back(total);
  }
  for (double& c : cdf_) c /= total;
}

int Popularity::shift(TimeUs now) const {
  if (period_ <= 0 || drift_ranks_ == 0) return 0;
  const std::int64_t epochs = now / period_;
  return static_cast<int>((epochs * drift_ranks_) % discs());
}

DiscId Popularity::draw(Rng& rng, TimeUs now) const {
  const double u = uniform01(rng);
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
  const int rank = static_cast<int>(std::min<std::ptrdiff_t>(it - cdf_.begin(), discs() - 1));
  return ranking_[static_cast<std::size_t>((rank + shift(now)) % discs())];
}

double Popularity::probability(DiscId d, TimeUs now) const {
  if (d < 0 || d >= discs()) return 0.0;
  const int base = rank_of_[static_cast<std::size_t>(d)];
  const int rank = ((base - shift(now)) % discs() + discs()) % discs();
  const double below = rank == 0 ? 0.0 : cdf_[static_cast<std::size_t>(rank - 1)];
  return cdf_[static_cast<std::size_t>(rank)] - below;
}

namespace {

double priority_of(const Workload& w, Rng& rng) {
  double u = uniform01(rng);
  for (const auto& c : w.priorities) {
    if (u < c.share) return c.factor;
    u -= c.share;
  }
  return w.priorities.back().factor;
}

}  // namespace

ArrivalStream::ArrivalStream(Workload w, Popularity popularity, double rate_per_min, std::uint64_t seed)
    : workload_(std::move(w)),
      popularity_(std::move(popularity)),
      mean_gap_s_(60.0 / rate_per_min),
      times_(seed * 4 + 1),
      choices_(seed * 4 + 2),
      durations_(seed * 4 + 3) {
  if (!(rate_per_min > 0.0)) throw std::invalid_argument("arrival rate must be positive");
}

Arrival ArrivalStream::next() {
  const Workload& w = workload_;
  t_s_ += exponential(times_, mean_gap_s_);
  Arrival a;
  a.at = core::from_seconds(t_s_);
  a.over_requesting = w.over_requesting_users > 0 && uniform01(choices_) < w.over_requesting_share;
  if (a.over_requesting) {
    const auto k = static_cast<int>(uniform01(choices_) * w.over_requesting_users);
    a.user = "greedy" + std::to_string(std::min(k, w.over_requesting_users - 1));
  } else {
    a.user = "u" + std::to_string(fresh_++);
  }
  a.disc = popularity_.draw(choices_, a.at);
  a.priority = priority_of(w, choices_);
  a.listening = w.listening.sample(durations_);
  a.patience = w.patience.sample(durations_);
  return a;
}

namespace {

// The hint (if any) before arrival `a`, the `i`th of its trace.
std::optional<HintArrival> draw_hint(const HintModel& model, const Arrival& a, std::size_t i,
                                     const Popularity& popularity, Rng& rng) {
  // Every draw is made for every arrival, so one model's setting does not
  // shift another's numbers.
  const bool hinted = uniform01(rng) < model.share;
  const TimeUs lead = std::min(model.lead.sample(rng), core::from_seconds(kMaxHintLeadS));
  const bool right = uniform01(rng) < model.accuracy;
  DiscId other = popularity.draw(rng, a.at);
  if (!hinted) return std::nullopt;
  if (!right && popularity.discs() > 1)
    while (other == a.disc) other = popularity.draw(rng, a.at);
  return HintArrival{std::max<TimeUs>(0, a.at - lead), i, right ? a.disc : other};
}

constexpr std::uint64_t hint_seed(std::uint64_t seed) { return seed * 4 + 5; }  // of its own: the arrivals do not move

}  // namespace

std::vector<HintArrival> generate_hints(const HintModel& model, const std::vector<Arrival>& arrivals,
                                        const Popularity& popularity, std::uint64_t seed) {
  Rng rng(hint_seed(seed));
  std::vector<HintArrival> out;
  for (std::size_t i = 0; i < arrivals.size(); ++i)
    if (auto h = draw_hint(model, arrivals[i], i, popularity, rng)) out.push_back(*h);
  std::stable_sort(out.begin(), out.end(), [](const HintArrival& x, const HintArrival& y) { return x.at < y.at; });
  return out;
}

HintedArrivalStream::HintedArrivalStream(Workload w, Popularity popularity, double rate_per_min, std::uint64_t seed)
    : model_(w.hints),
      popularity_(popularity),
      arrivals_(std::move(w), std::move(popularity), rate_per_min, seed),
      rng_(hint_seed(seed)) {}

// Pulls arrivals until one comes after `until` (with its hint drawn): no
// arrival not yet pulled can have a hint before until - kMaxHintLeadS.
void HintedArrivalStream::look_ahead(TimeUs until) {
  while (ahead_.empty() || horizon_ <= until) {
    Arrival a = arrivals_.next();
    horizon_ = a.at;
    if (model_)
      if (auto h = draw_hint(*model_, a, pulled_, popularity_, rng_))
        hints_.emplace(h->at, Item{true, a, h->at, h->disc});
    ++pulled_;
    ahead_.push_back(std::move(a));
  }
}

TimeUs HintedArrivalStream::next_at() {
  const TimeUs lead = core::from_seconds(kMaxHintLeadS);
  look_ahead(-1);
  TimeUs at = ahead_.front().at;
  if (!hints_.empty()) at = std::min(at, hints_.begin()->first);
  if (model_) look_ahead(at + lead);
  if (!hints_.empty()) at = std::min(at, hints_.begin()->first);
  return at;
}

HintedArrivalStream::Item HintedArrivalStream::next() {
  const TimeUs at = next_at();
  // A hint before the request at the same instant: the page comes first.
  if (!hints_.empty() && hints_.begin()->first == at) {
    Item h = hints_.begin()->second;
    hints_.erase(hints_.begin());
    return h;
  }
  Item r{false, ahead_.front(), ahead_.front().at, ahead_.front().disc};
  ahead_.pop_front();
  return r;
}

std::vector<Arrival> generate_arrivals(const Workload& w, const Popularity& popularity, double rate_per_min,
                                       TimeUs horizon, std::uint64_t seed) {
  ArrivalStream stream(w, popularity, rate_per_min, seed);
  std::vector<Arrival> out;
  for (Arrival a = stream.next(); a.at < horizon; a = stream.next()) out.push_back(std::move(a));
  return out;
}

}  // namespace mhm::sim
