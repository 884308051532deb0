#include "mhm/core/housekeeper.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mhm::core {

namespace {
constexpr double kEps = 1e-9;
std::size_t ix(int i) { return static_cast<std::size_t>(i); }
double sane_weight(double w) { return w > 0.0 && std::isfinite(w) ? w : 0.0; }
}  // namespace

Housekeeper::Housekeeper(const PlantConfig& cfg, const TimingModel& timing)
    : timing_(timing),
      shelves_(cfg.column.shelves),
      handling_s_(to_seconds(timing.pick() + timing.place())),
      hysteresis_(cfg.housekeeper.hysteresis),
      half_life_s_(cfg.housekeeper.half_life_h * 3600.0) {
  if (cfg.column.player_levels.empty() || shelves_ <= 0)
    throw std::invalid_argument("Housekeeper: a column needs shelves and at least one player");
  for (int l = 0; l < shelves_; ++l) {
    double best = std::numeric_limits<double>::infinity();
    for (int p : cfg.column.player_levels) best = std::min(best, move_s(l, p));
    delivery_.push_back(best);
  }
  // park_level weighs every shelf against every disc: look the moves up.
  if (shelves_ <= kMaxTableShelves) {
    std::vector<double> table(ix(shelves_ * shelves_));
    for (int a = 0; a < shelves_; ++a)
      for (int b = 0; b < shelves_; ++b) table[ix(a * shelves_ + b)] = move_s(a, b);
    shelf_move_s_ = std::move(table);
  }
  by_delivery_.resize(ix(shelves_));
  std::iota(by_delivery_.begin(), by_delivery_.end(), 0);
  std::stable_sort(by_delivery_.begin(), by_delivery_.end(),
                   [&](int a, int b) { return delivery_[ix(a)] < delivery_[ix(b)]; });
}

double Housekeeper::move_s(int from, int to) const {
  if (!shelf_move_s_.empty() && from >= 0 && from < shelves_ && to >= 0 && to < shelves_)
    return shelf_move_s_[ix(from * shelves_ + to)];
  return to_seconds(timing_.move(from, to));
}

double Housekeeper::delivery_s(int level) const {
  if (level < 0 || level >= shelves_) return std::numeric_limits<double>::infinity();
  return delivery_[ix(level)];
}

double Housekeeper::ideal_delivery_s(std::size_t rank) const {
  return delivery_[ix(by_delivery_[std::min(rank, by_delivery_.size() - 1)])];
}

Housekeeper::ColumnDiscs Housekeeper::column_discs(int column, const PlantState& s,
                                                   const std::vector<double>& popularity, DiscId except) const {
  if (popularity.size() < ix(s.discs()))
    throw std::invalid_argument("Housekeeper: popularity has " + std::to_string(popularity.size()) + " entries for " +
                                std::to_string(s.discs()) + " discs");
  ColumnDiscs cd;
  for (int l = 0; l < shelves_; ++l) {
    const DiscId d = s.shelf(column, l);
    if (d == kNoDisc || d == except) continue;
    cd.disc.push_back(d);
    cd.level.push_back(l);
    cd.weight.push_back(sane_weight(popularity[ix(d)]));
    cd.popularity_sum += cd.weight.back();
  }
  // Without any recorded request every disc of the column is equally likely.
  const double n = static_cast<double>(cd.weight.size());
  for (double w : cd.weight) cd.share.push_back(cd.popularity_sum > 0.0 ? w / cd.popularity_sum : 1.0 / n);
  return cd;
}

Housekeeper::Ranking Housekeeper::ranking(const ColumnDiscs& cd) {
  Ranking r;
  r.order.resize(cd.disc.size());
  std::iota(r.order.begin(), r.order.end(), 0);
  std::sort(r.order.begin(), r.order.end(), [&](std::size_t a, std::size_t b) {
    if (cd.weight[a] != cd.weight[b]) return cd.weight[a] > cd.weight[b];
    return cd.disc[a] < cd.disc[b];
  });
  r.rank.resize(r.order.size());
  for (std::size_t k = 0; k < r.order.size(); ++k) r.rank[r.order[k]] = k;
  return r;
}

double Housekeeper::expected_service_s(int column, int level, const PlantState& s,
                                       const std::vector<double>& popularity) const {
  const ColumnDiscs cd = column_discs(column, s, popularity);
  double expected = 0.0;
  for (std::size_t i = 0; i < cd.disc.size(); ++i)
    expected += cd.share[i] * (move_s(level, cd.level[i]) + handling_s_ + delivery_[ix(cd.level[i])]);
  return expected;
}

int Housekeeper::park_level(int column, const PlantState& s, const std::vector<double>& popularity) const {
  const ColumnDiscs cd = column_discs(column, s, popularity);
  if (cd.disc.empty()) return s.gripper_level(column);
  // Only the access move depends on where the gripper waits.
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int level : by_delivery_) {
    double cost = 0.0;
    for (std::size_t i = 0; i < cd.disc.size(); ++i) cost += cd.share[i] * move_s(level, cd.level[i]);
    if (cost < best_cost - kEps) {
      best = level;
      best_cost = cost;
    }
  }
  return best;
}

std::vector<int> Housekeeper::free_shelves(int column, const PlantState& s) const {
  std::vector<int> free;
  for (int level : by_delivery_)
    if (s.shelf(column, level) == kNoDisc) free.push_back(level);
  return free;
}

bool Housekeeper::worth(double gain_s, double cost_s) const {
  return gain_s > kMinGainS && gain_s > hysteresis_ * cost_s;
}

std::optional<Housekeeper::Offer> Housekeeper::owner(const ColumnDiscs& cd, const Ranking& r, int level,
                                                     std::size_t above_rank) const {
  const double d_to = delivery_[ix(level)];
  for (std::size_t k = 0; k < std::min(above_rank, r.order.size()); ++k) {
    const std::size_t i = r.order[k];
    const double d_i = delivery_[ix(cd.level[i])];
    const double gain = cd.share[i] * (d_i - d_to);
    if (d_i > d_to && worth(gain, cd.share[i] * d_i)) return Offer{i, gain, level, i};
  }
  return std::nullopt;
}

// Promotion: each free shelf goes to the most popular disc it is markedly nearer for.
std::optional<Housekeeper::Offer> Housekeeper::promotion(const ColumnDiscs& cd, const Ranking& r,
                                                         const std::vector<int>& free) const {
  std::optional<Offer> best;
  for (int to : free) {
    const auto offer = owner(cd, r, to);
    if (offer && (!best || offer->gain_s > best->gain_s)) best = Offer{offer->disc, offer->gain_s, to, offer->disc};
  }
  return best;
}

// Eviction: j leaves its shelf for the nearest free shelf beyond it, so that the
// shelf's owner i (more popular) takes it next, and j comes back to i's old
// shelf if that is worth it; proposed only when the whole exchange is worth it.
std::optional<Housekeeper::Offer> Housekeeper::eviction(const ColumnDiscs& cd, const Ranking& r,
                                                        const std::vector<int>& free) const {
  std::optional<Offer> best;
  for (std::size_t j = 0; j < cd.disc.size(); ++j) {
    const double d_j = delivery_[ix(cd.level[j])];
    const auto beyond = std::find_if(free.begin(), free.end(), [&](int level) { return delivery_[ix(level)] > d_j; });
    if (beyond == free.end()) continue;
    const auto offer = owner(cd, r, cd.level[j], r.rank[j]);  // more popular than j
    if (!offer) continue;
    const std::size_t i = offer->disc;
    const double d_i = delivery_[ix(cd.level[i])], d_to = delivery_[ix(*beyond)];
    const bool comes_back = d_to > d_i && worth(cd.share[j] * (d_to - d_i), cd.share[j] * d_to);
    const double d_back = comes_back ? d_i : d_to;
    const double net = cd.share[i] * (d_i - d_j) - cd.share[j] * (d_back - d_j);
    if (worth(net, cd.share[i] * d_i + cd.share[j] * d_j) && (!best || net > best->gain_s))
      best = Offer{j, net, *beyond, i, 2};
  }
  return best;
}

double Housekeeper::rate_per_s(const ColumnDiscs& cd) const { return cd.popularity_sum * std::log(2.0) / half_life_s_; }

double Housekeeper::column_rate_per_s(int column, const PlantState& s, const std::vector<double>& popularity) const {
  return rate_per_s(column_discs(column, s, popularity));
}

bool Housekeeper::pays(double saving_s, double cost_s, double load) const {
  // A request delayed at load rho delays the queue behind it: 1 / (1 - rho) in all.
  if (load >= kMaxLoad) return false;
  return saving_s > (1.0 + hysteresis_) * cost_s / (1.0 - load);
}

// The column's gripper load: its requests, each a delivery and a return of
// about the expected service from where the gripper waits.
double Housekeeper::load(const ColumnDiscs& cd, int gripper_level) const {
  double service = 0.0;
  for (std::size_t i = 0; i < cd.disc.size(); ++i)
    service += cd.share[i] * (move_s(gripper_level, cd.level[i]) + handling_s_ + delivery_[ix(cd.level[i])]);
  return rate_per_s(cd) * 2.0 * service;
}

// The beneficiary's delivery difference, saved at its next request if that
// comes while the estimate holds.
double Housekeeper::relocation_saving_s(const ColumnDiscs& cd, const Offer& o) const {
  const double share = cd.share[o.beneficiary];
  if (!(share > 0.0)) return 0.0;
  return o.gain_s / share * -std::expm1(-cd.weight[o.beneficiary]);
}

// The approach (when the gripper is elsewhere) and each hand-off are busy
// spells of their own; an eviction's promotion is counted as long as it.
double Housekeeper::relocation_cost_s(const ColumnDiscs& cd, const Offer& o, int gripper_level) const {
  const double rate = rate_per_s(cd);
  const int from = cd.level[o.disc];
  const double hand_off = handling_s_ + move_s(from, o.to_level);
  return exposure_s(rate, move_s(gripper_level, from)) + o.hand_offs * exposure_s(rate, hand_off);
}

std::optional<HousekeepingMove> Housekeeper::relocation(int column, const PlantState& s, const ColumnDiscs& cd) const {
  const std::vector<int> free = free_shelves(column, s);
  if (free.empty() || cd.popularity_sum <= 0.0) return std::nullopt;
  const Ranking r = ranking(cd);
  auto offer = promotion(cd, r, free);
  if (!offer) offer = eviction(cd, r, free);
  if (!offer) return std::nullopt;
  const int at = s.gripper_level(column);
  if (!pays(relocation_saving_s(cd, *offer), relocation_cost_s(cd, *offer, at), load(cd, at))) return std::nullopt;
  if (at != cd.level[offer->disc]) {
    // The approach first, alone: a request arriving meanwhile waits for this move only.
    HousekeepingMove approach{HousekeepingMove::Kind::Park, column};
    approach.park_level = cd.level[offer->disc];
    approach.gain_s = offer->gain_s;
    return approach;
  }
  HousekeepingMove move{HousekeepingMove::Kind::Relocate, column};
  move.disc = cd.disc[offer->disc];
  move.from_level = cd.level[offer->disc];
  move.to_level = offer->to_level;
  move.gain_s = offer->gain_s;
  return move;
}

std::optional<HousekeepingMove> Housekeeper::propose(int column, const PlantState& s,
                                                     const std::vector<double>& popularity) const {
  if (s.gripper(column) != kNoDisc) return std::nullopt;
  const ColumnDiscs cd = column_discs(column, s, popularity);
  if (cd.disc.empty()) return std::nullopt;
  if (auto move = relocation(column, s, cd)) return move;
  const int park = park_level(column, s, popularity);
  const int at = s.gripper_level(column);
  if (std::abs(at - park) <= 1) return std::nullopt;
  const double gain = expected_service_s(column, at, s, popularity) - expected_service_s(column, park, s, popularity);
  // The next request of the column gains; those arriving during the move wait for its end.
  if (gain < kMinParkGainS || !pays(gain, exposure_s(rate_per_s(cd), move_s(at, park)), load(cd, park)))
    return std::nullopt;
  HousekeepingMove move{HousekeepingMove::Kind::Park, column};
  move.park_level = park;
  move.gain_s = gain;
  return move;
}

int Housekeeper::return_shelf(int column, DiscId d, const PlantState& s, const std::vector<double>& popularity) const {
  const ColumnDiscs cd = column_discs(column, s, popularity, d);
  const double mine = s.known_disc(d) ? sane_weight(popularity[ix(d)]) : 0.0;
  std::size_t rank = 0;
  for (std::size_t i = 0; i < cd.disc.size(); ++i)
    if (cd.weight[i] > mine || (cd.weight[i] == mine && cd.disc[i] < d)) ++rank;
  const double ideal = ideal_delivery_s(rank);
  int best = -1;
  double best_miss = std::numeric_limits<double>::infinity();
  for (int level : by_delivery_) {  // nearest the players first: ties go nearer
    if (s.shelf(column, level) != kNoDisc) continue;
    const double miss = std::abs(delivery_[ix(level)] - ideal);
    if (miss < best_miss - kEps) {
      best = level;
      best_miss = miss;
    }
  }
  return best;
}

}  // namespace mhm::core
