#include "mhm/core/statistics.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace mhm::core {

namespace {
// Requests are added with weight growth(now) instead of decaying every stored
// weight, so a record is O(1). Rebasing the reference every 64 half-lives keeps
// the growth factor below 2^64 (far from double overflow) for any run length.
constexpr double kRebaseHalfLives = 64.0;
}  // namespace

RequestStatistics::RequestStatistics(int discs, double half_life_s) : half_life_s_(half_life_s) {
  if (discs < 0) throw std::invalid_argument("RequestStatistics: negative disc count");
  if (!(half_life_s > 0.0) || !std::isfinite(half_life_s))
    throw std::invalid_argument("RequestStatistics: half-life must be > 0 s");
  raw_.assign(static_cast<std::size_t>(discs), 0.0);
}

double RequestStatistics::growth(TimeUs now) const { return std::exp2(to_seconds(now - reference_) / half_life_s_); }

void RequestStatistics::rebase(TimeUs now) {
  const double scale = 1.0 / growth(now);
  for (double& w : raw_) w *= scale;
  raw_total_ = std::accumulate(raw_.begin(), raw_.end(), 0.0);  // drops accumulated rounding
  reference_ = now;
}

const std::vector<double>& RequestStatistics::weights_at(TimeUs now) {
  if (now != cached_at_) {
    cached_ = weights(now);
    cached_at_ = now;
  }
  return cached_;
}

void RequestStatistics::record(DiscId d, TimeUs now) {
  cached_at_ = -1;
  if (d < 0 || d >= discs()) throw std::out_of_range("RequestStatistics::record: unknown disc " + std::to_string(d));
  if (std::abs(to_seconds(now - reference_)) > kRebaseHalfLives * half_life_s_) rebase(now);
  const double g = growth(now);
  raw_[static_cast<std::size_t>(d)] += g;
  raw_total_ += g;
}

double RequestStatistics::weight(DiscId d, TimeUs now) const {
  if (d < 0 || d >= discs()) return 0.0;
  return raw_[static_cast<std::size_t>(d)] / growth(now);
}

std::vector<double> RequestStatistics::weights(TimeUs now) const {
  const double scale = 1.0 / growth(now);
  std::vector<double> out(raw_);
  for (double& w : out) w *= scale;
  return out;
}

double RequestStatistics::total(TimeUs now) const { return raw_total_ / growth(now); }

void RequestStatistics::restore(std::vector<double> raw, TimeUs reference) {
  cached_at_ = -1;
  if (raw.size() != raw_.size())
    throw std::invalid_argument("RequestStatistics::restore: " + std::to_string(raw.size()) + " weights for " +
                                std::to_string(raw_.size()) + " discs");
  for (double w : raw)
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("RequestStatistics::restore: negative or non-finite weight");
  raw_ = std::move(raw);
  raw_total_ = std::accumulate(raw_.begin(), raw_.end(), 0.0);
  reference_ = reference;
}

}  // namespace mhm::core
