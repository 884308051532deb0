#pragma once
// The paper's housekeeper. When a column has no user work, its gripper can
// (a) park where the expected time to serve the column's next request is least,
// and (b) relocate one disc at a time so that popular discs sit near the
// players and unpopular ones away. Everything is computed with the real
// TimingModel (trapezoidal moves), not with level distances.
//
// Relocation, per column, to lower sum over its discs of p(d) * delivery(shelf):
//  - delivery(l): time from shelf l to the nearest player of the column;
//  - p(d): the disc's popularity normalised over the column's shelves;
//  - a move is worth it when its gain (s per request of the column) exceeds both
//    an absolute floor and hysteresis * the expected delivery cost it acts on.
//  Promotion: a free shelf goes to the most popular disc for which it is
//    markedly nearer (not to the one that gains most), so popular discs come
//    first and an unpopular one never takes a place a popular one wants.
//  Eviction: when no free shelf is worth a move, a less popular disc j leaves a
//    near shelf for the nearest free shelf beyond it, when the whole exchange is
//    worth it: the shelf's owner i (more popular) takes it next, and j comes back
//    to i's old shelf when that is worth it. Two discs of nearly equal
//    popularity gain (p_i - p_j) * (delivery difference) from trading places,
//    far below the hysteresis: they never swap back and forth.
//  Every promotion lowers the sum by more than the floor, and an eviction is
//  followed by the promotions that repay it, so with static popularity repeated
//  propose/apply stops.
//
// Every move must pay for itself against the requests that may arrive while
// the gripper is busy with it (docs/RESULTS.md, "The housekeeper"):
//  - the column's arrival rate is read from the decayed counts: a steady rate
//    lambda leaves a total weight of lambda * half_life / ln 2;
//  - a request arriving during a busy spell of T s waits on average T / 2, so
//    the spell costs the column's requests lambda * T^2 / 2 s of waiting;
//  - a relocation saves its disc's delivery difference once, at that disc's
//    next request (which then returns it to the shelf its rank deserves), and
//    that request comes within the estimate's lifetime (half_life / ln 2) with
//    probability 1 - exp(-w), w the disc's decayed count;
//  - a park saves the difference in expected service of the next request.
//  A move is proposed only when its saving exceeds (1 + hysteresis) times its
//  cost over (1 - rho), rho the column's estimated gripper load (each request a
//  delivery and a return): a delayed request delays the queue behind it. At a
//  load of kMaxLoad and above the column is left alone: the regime of the
//  kiosk at 20 requests a minute, where every move measured costs more than
//  it brings. A relocation starts with the gripper already at the disc's shelf: the
//  approach is proposed first as a park, so a request arriving meanwhile waits
//  at most for that move, and one arriving during the hand-off at most for the
//  rest of that pick, carry and place.

#include <cstdint>
#include <optional>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/core/timing.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

struct HousekeepingMove {
  enum class Kind { Park, Relocate } kind;
  int column;
  int park_level{-1};                // Park: where to wait
  DiscId disc{kNoDisc};              // Relocate: which disc
  int from_level{-1}, to_level{-1};  // Relocate: shelf levels in the column
  double gain_s{0};                  // expected saving (s per request of the column) it
                                     // brings; for an eviction, that of the whole exchange
};

class Housekeeper {
 public:
  // A relocation must save at least this much per request of its column.
  static constexpr double kMinGainS = 0.002;
  // A park must save the next request at least this much.
  static constexpr double kMinParkGainS = 0.05;
  // At this estimated gripper load and above, the column is left alone.
  static constexpr double kMaxLoad = 0.45;
  // Up to this many shelves per column, shelf-to-shelf moves are tabulated.
  static constexpr int kMaxTableShelves = 1024;

  // Throws std::invalid_argument for a column without shelves or players.
  Housekeeper(const PlantConfig& cfg, const TimingModel& timing);

  // Expected time for this column's gripper, waiting at `level`, to serve the next request of
  // the column: sum over discs on its shelves of p(d) * (move(level, shelf) + pick +
  // move(shelf, nearest player level) + place), p from `popularity` normalised over the column
  // (uniform when the column has no recorded popularity). `popularity` is indexed by disc id.
  double expected_service_s(int column, int level, const PlantState& s, const std::vector<double>& popularity) const;
  // The shelf level minimising expected_service_s (ties: nearer the players).
  int park_level(int column, const PlantState& s, const std::vector<double>& popularity) const;
  // The best single housekeeping task for an idle column (its gripper empty in `s`), or nullopt
  // when nothing is worth doing: first a relocation whose gain passes the hysteresis, else a
  // park if the gripper is not already at (or within one level of) the park level.
  std::optional<HousekeepingMove> propose(int column, const PlantState& s, const std::vector<double>& popularity) const;
  // A free shelf in `column` (in state s) for a returned disc, fitting its popularity rank: popular
  // discs near the players, unpopular ones far. -1 if the column is full.
  int return_shelf(int column, DiscId d, const PlantState& s, const std::vector<double>& popularity) const;

  // Time from shelf `level` to the nearest player level of a column, s.
  double delivery_s(int level) const;
  // Requests per second to the discs on the column's shelves, from the decayed counts.
  double column_rate_per_s(int column, const PlantState& s, const std::vector<double>& popularity) const;
  // Expected waiting a busy spell of `busy_s` adds to a column receiving `rate_per_s` requests.
  static double exposure_s(double rate_per_s, double busy_s) { return 0.5 * rate_per_s * busy_s * busy_s; }

 private:
  struct ColumnDiscs {
    std::vector<DiscId> disc;
    std::vector<int> level;
    std::vector<double> weight;  // popularity as given (negative or non-finite read as 0)
    std::vector<double> share;   // weight normalised over the column
    double popularity_sum{0.0};
  };

  ColumnDiscs column_discs(int column, const PlantState& s, const std::vector<double>& popularity,
                           DiscId except = kNoDisc) const;
  double move_s(int from, int to) const;
  // Delivery time of the shelf a disc of this popularity rank deserves.
  double ideal_delivery_s(std::size_t rank) const;
  // The column's discs by popularity, most popular first (ties by disc id).
  struct Ranking {
    std::vector<std::size_t> order;  // indices in ColumnDiscs
    std::vector<std::size_t> rank;   // rank[order[k]] == k
  };
  static Ranking ranking(const ColumnDiscs& cd);
  std::optional<HousekeepingMove> relocation(int column, const PlantState& s, const ColumnDiscs& cd) const;
  // A relocation candidate.
  struct Offer {
    std::size_t disc;  // index in ColumnDiscs
    double gain_s;
    int to_level;
    std::size_t beneficiary;  // the disc whose next request is faster (index in ColumnDiscs)
    int hand_offs{1};         // an eviction needs the promotion after it
  };
  double rate_per_s(const ColumnDiscs& cd) const;
  // Saving over the estimate's lifetime, against the waiting the move's busy spells cost.
  bool pays(double saving_s, double cost_s, double load) const;
  double load(const ColumnDiscs& cd, int gripper_level) const;
  double relocation_saving_s(const ColumnDiscs& cd, const Offer& o) const;
  double relocation_cost_s(const ColumnDiscs& cd, const Offer& o, int gripper_level) const;
  // The column's free shelf levels, nearest the players first.
  std::vector<int> free_shelves(int column, const PlantState& s) const;
  bool worth(double gain_s, double cost_s) const;
  // The most popular disc, among the `above_rank` most popular, for which shelf
  // `level` is worth a move.
  std::optional<Offer> owner(const ColumnDiscs& cd, const Ranking& r, int level,
                             std::size_t above_rank = SIZE_MAX) const;
  std::optional<Offer> promotion(const ColumnDiscs& cd, const Ranking& r, const std::vector<int>& free) const;
  std::optional<Offer> eviction(const ColumnDiscs& cd, const Ranking& r, const std::vector<int>& free) const;

  TimingModel timing_;
  int shelves_;
  double handling_s_;  // pick + place
  double hysteresis_;
  double half_life_s_;
  std::vector<double> delivery_;      // by shelf level
  std::vector<int> by_delivery_;      // shelf levels, nearest the players first
  std::vector<double> shelf_move_s_;  // move_s between shelves, when there are not too many
};

}  // namespace mhm::core
