#pragma once
// The plant and the manager's parameters, loaded from YAML (launch/plant.yaml).
// Nothing about the plant is hard-coded anywhere else: every part takes a
// PlantConfig.

#include <string>
#include <variant>
#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::core {

struct ColumnSpec {
  int shelves{100};                               // at levels 0 .. shelves-1, from the bottom
  std::vector<int> player_levels{100, 101, 102};  // one level per player, none on a shelf
  int carousel_level{-1};                         // where a gripper meets the carousel
};

struct GripperSpec {
  double v_max_m_s{1.0};
  double a_max_m_s2{2.0};
  double shelf_pitch_m{0.025};
  double pick_s{1.5};
  double place_s{1.5};
};

struct CarouselSpec {
  int slots{10};
  double v_max_deg_s{90.0};
  double a_max_deg_s2{180.0};
};

struct PlayerSpec {
  double load_s{2.0};
  double eject_s{2.0};
};

struct MatrixSpec {
  double connect_s{0.2};
};

struct PlannerSpec {
  std::string policy{"spt_aging"};  // fifo | spt | spt_aging (docs/RESULTS.md, "The policy that wins")
  double timeout_factor{3.0};       // an action is missing after factor * estimate + margin
  double timeout_margin_s{2.0};
  // A silent agent's action in flight waits this long for its word (a board
  // cut off for 30 s comes back within it); past it, its outcome is unknown.
  double silence_bound_s{60.0};
  // Heard again, neither under way nor ended there: the command never reached
  // it, which this long after its return is sure (resends come every 100 ms,
  // a held command is refused within its cause bound).
  double never_reached_after_s{3.0};
};

struct UsersSpec {
  double default_priority{1.0};  // multiplies estimates: lower is served sooner
  int max_active_requests{2};    // accepted, not yet ended, per user
  int max_requests_per_window{10};
  double window_s{600.0};
  double disqualify_s{900.0};
};

struct HousekeeperSpec {
  bool enabled{true};
  double half_life_h{6.0};   // request statistics decay
  double idle_delay_s{5.0};  // a column must be idle this long before housekeeping
  double hysteresis{0.25};   // relative gain a move must bring
};

// Browsing hints (mhm/hint): a user looking at a disc's page. The manager
// may fetch the disc ahead while the column is idle (manager/core hint_book.hpp).
struct HintsSpec {
  bool enabled{true};
  double horizon_s{60.0};        // a hint not followed by a request within this is wrong
  int max_per_user_per_min{12};  // more is a flood: refused
  int reserve_players{1};        // free players a column keeps for real requests
  double max_load{0.5};          // a column's estimated gripper load from which hints are ignored
};

struct PlantConfig {
  std::string source{"<defaults>"};  // file it came from, for messages
  int columns{5};
  ColumnSpec column{};
  GripperSpec gripper{};
  CarouselSpec carousel{};
  PlayerSpec player{};
  MatrixSpec matrix{};
  int posts{30};
  int discs{480};
  PlannerSpec planner{};
  UsersSpec users{};
  HousekeeperSpec housekeeper{};
  HintsSpec hints{};

  int players_per_column() const { return static_cast<int>(column.player_levels.size()); }
  int players() const { return columns * players_per_column(); }
  int shelves() const { return columns * column.shelves; }
  int column_of_player(int player_id) const { return player_id / players_per_column(); }
  int player_level(int player_id) const {
    return column.player_levels[static_cast<std::size_t>(player_id % players_per_column())];
  }
  // Columns stand star-shaped around the carousel.
  double column_angle_deg(int column_index) const { return 360.0 * column_index / columns; }
  double slot_angle_deg(int slot) const { return 360.0 * slot / carousel.slots; }
};

struct ConfigError {
  std::string file;
  std::string key;  // dotted path, e.g. "gripper.v_max_m_s"
  std::string problem;
  std::string message() const { return file + ": " + key + ": " + problem; }
};

// Loads and validates a plant file. Refuses (never defaults silently) an
// unknown key, a wrong type, a missing section, a non-positive speed,
// more discs than shelves, a player level on a shelf, duplicate levels.
std::variant<PlantConfig, ConfigError> load_plant_config(const std::string& path);
std::variant<PlantConfig, ConfigError> parse_plant_config(const std::string& yaml_text, const std::string& source_name);
// Validates a config built in code (tests, simulator); empty key when fine.
std::variant<PlantConfig, ConfigError> validate(PlantConfig cfg);

}  // namespace mhm::core
