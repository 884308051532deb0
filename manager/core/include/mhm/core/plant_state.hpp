#pragma once
// What is where in the plant, as the manager believes it. The paper's three
// views are three PlantState values:
//  current   - built from end-of-action reports only;
//  virtual   - current plus the effects of the actions in flight;
//  predicted - after every action in the procedural net has run.
// Each is obtained by apply()ing action effects, assumed successful.

#include <optional>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

enum class PlayerMode : std::uint8_t { Empty, Tray, Loaded, Playing };
const char* to_string(PlayerMode m);  // "empty", "tray", "loaded", "playing"

class PlantState {
 public:
  PlantState() = default;
  // The factory layout: disc d in column d % columns, on level d / columns.
  // The housekeeper then moves discs as their popularity becomes known.
  static PlantState initial(const PlantConfig& cfg);
  // An empty plant of the config's shape (no discs).
  static PlantState empty(const PlantConfig& cfg);

  // The effect of a successful action. Returns an error text when the action
  // is impossible in this state (a planner bug); the state is then unchanged.
  std::optional<std::string> apply(const Action& a);
  // The effect of a peer's action reported done, for an observer that sees
  // only part of the plant (an agent mirrors only its peers, see
  // mhm/wire/partitions.hpp): the report is the truth, so a pick or place
  // moves the disc it names from wherever this state had it, and a player
  // action sets the mode it leads to. Never refuses; an impossible action
  // kind or index is ignored.
  void mirror(const Action& a);

  int columns() const { return columns_; }
  int shelves_per_column() const { return shelves_; }
  int slots() const { return static_cast<int>(slot_.size()); }
  int players() const { return static_cast<int>(player_disc_.size()); }
  int discs() const { return static_cast<int>(where_.size()); }

  DiscId shelf(int column, int level) const;
  DiscId gripper(int column) const { return gripper_[static_cast<std::size_t>(column)]; }
  int gripper_level(int column) const { return gripper_level_[static_cast<std::size_t>(column)]; }
  DiscId slot(int s) const { return slot_[static_cast<std::size_t>(s)]; }
  double carousel_angle() const { return carousel_angle_; }
  DiscId player_disc(int p) const { return player_disc_[static_cast<std::size_t>(p)]; }
  PlayerMode player_mode(int p) const { return player_mode_[static_cast<std::size_t>(p)]; }
  // Player connected to a post, -1 when none.
  int post_player(PostId post) const;
  int posts() const { return static_cast<int>(post_player_.size()); }

  bool known_disc(DiscId d) const { return d >= 0 && d < discs(); }
  Place where(DiscId d) const { return where_[static_cast<std::size_t>(d)]; }
  // Why the gripper of `column` cannot reach `p` now (wrong column, wrong
  // level, slot not aligned), or nullopt when it can.
  std::optional<std::string> reachable(int column, const Place& p) const;
  // The level of a player or of the carousel port in its column.
  int player_level(int player_id) const {
    return player_levels_[static_cast<std::size_t>(player_id % players_per_column_)];
  }
  int carousel_level() const { return carousel_level_; }
  int players_per_column() const { return players_per_column_; }
  // The carousel slot aligned with a column's port at the current angle, -1 if none.
  int aligned_slot(int column) const;

  // Directly set contents (initial layout, reconciliation with agents' truth).
  void put(DiscId d, Place p);
  void set_gripper_level(int column, int level);
  void set_carousel_angle(double deg) { carousel_angle_ = deg; }
  void set_player_mode(int p, PlayerMode m) { player_mode_[static_cast<std::size_t>(p)] = m; }

  bool operator==(const PlantState&) const = default;

 private:
  DiscId* at(const Place& p);  // nullptr for PlaceKind::None
  std::size_t shelf_index(int column, int level) const;

  int columns_{0};
  int shelves_{0};
  int players_per_column_{0};
  int carousel_level_{-1};
  std::vector<int> player_levels_;
  std::vector<double> column_angle_;
  std::vector<double> slot_angle_;
  std::vector<DiscId> shelf_;
  std::vector<DiscId> gripper_;
  std::vector<int> gripper_level_;
  std::vector<DiscId> slot_;
  double carousel_angle_{0.0};
  std::vector<DiscId> player_disc_;
  std::vector<PlayerMode> player_mode_;
  std::vector<int> post_player_;
  std::vector<Place> where_;
};

}  // namespace mhm::core
