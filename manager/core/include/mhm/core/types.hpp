#pragma once
// Vocabulary of the manager core, named after the paper. Everything here is
// plain data: no middleware, no clock. Time is an integer count of
// microseconds, always passed in by the caller (DDS adapter, simulator, test).

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mhm::core {

using TimeUs = std::int64_t;
inline constexpr TimeUs kUsPerSecond = 1'000'000;
inline constexpr TimeUs kNever = INT64_MAX;

constexpr TimeUs from_seconds(double s) {
  return static_cast<TimeUs>(s * static_cast<double>(kUsPerSecond) + (s >= 0 ? 0.5 : -0.5));
}
constexpr double to_seconds(TimeUs t) { return static_cast<double>(t) / static_cast<double>(kUsPerSecond); }

using DiscId = std::int32_t;
inline constexpr DiscId kNoDisc = -1;
using RequestId = std::uint64_t;
using ActionId = std::uint64_t;
using PostId = std::int32_t;
using UserId = std::string;

enum class AgentKind : std::uint8_t { LinearElement, Carousel, Player, SwitchingMatrix };

// One physical agent. index is the column for a linear element, the global
// player number (column * players_per_column + i) for a player, 0 otherwise.
struct AgentId {
  AgentKind kind{AgentKind::LinearElement};
  std::int32_t index{0};
  auto operator<=>(const AgentId&) const = default;
};

inline AgentId linear_element(int column) { return {AgentKind::LinearElement, column}; }
inline AgentId carousel() { return {AgentKind::Carousel, 0}; }
inline AgentId player(int id) { return {AgentKind::Player, id}; }
inline AgentId switching_matrix() { return {AgentKind::SwitchingMatrix, 0}; }

// "linear_element/2", "carousel", "player/7", "switching_matrix".
std::string to_string(AgentId a);
// Parses to_string's output; false when the text names no agent.
bool parse_agent(const std::string& text, AgentId& out);

// Where a disc can be.
enum class PlaceKind : std::uint8_t { None, Shelf, Gripper, CarouselSlot, Player };

// Shelf: column and level. Gripper: column. CarouselSlot: index is the slot.
// Player: index is the global player number.
struct Place {
  PlaceKind kind{PlaceKind::None};
  std::int32_t column{-1};
  std::int32_t index{-1};
  auto operator<=>(const Place&) const = default;
};

inline Place shelf_place(int column, int level) { return {PlaceKind::Shelf, column, level}; }
inline Place gripper_place(int column) { return {PlaceKind::Gripper, column, 0}; }
inline Place slot_place(int slot) { return {PlaceKind::CarouselSlot, -1, slot}; }
inline Place player_place(int column, int player_id) { return {PlaceKind::Player, column, player_id}; }

std::string to_string(const Place& p);

// Elementary actions: what one agent is commanded to do.
//  Move       linear element: travel to `level`
//  Pick       linear element: take `disc` from `place` (shelf, player tray or carousel slot) at its level
//  Place      linear element: put `disc` into `place`
//  Rotate     carousel: turn to absolute angle `angle_deg`
//  Load       player: draw in and read `disc`
//  Play       player: start playing (ends at once; playing continues until Eject)
//  Eject      player: stop and push `disc` out onto the tray
//  Connect    switching matrix: connect `post` to `player`
//  Disconnect switching matrix: break `post` from `player`
enum class ActionKind : std::uint8_t { Move, Pick, Place, Rotate, Load, Play, Eject, Connect, Disconnect };

const char* to_string(ActionKind k);

struct Action {
  ActionId id{0};
  ActionKind kind{ActionKind::Move};
  AgentId agent{};
  std::int32_t level{0};
  Place place{};
  double angle_deg{0.0};
  DiscId disc{kNoDisc};
  std::int32_t player{-1};
  PostId post{-1};
  TimeUs estimate{0};  // expected duration from the timing model
  // Its parents addressed to other agents, as at dispatch: the peers' ends
  // that enable it (the carousel's rotation a place at the port waits for).
  // The agent holds the command until it has heard their reports.
  std::vector<ActionId> causes;
};

// End-of-action report sent by the agent that executed `id`.
struct ActionReport {
  ActionId id{0};
  AgentId agent{};
  bool ok{true};
  std::string reason;  // why it failed; empty on success
};

// What an agent heard again after a silence (its latest status) says of the
// action it had in flight: under way, ended (its report may never arrive: a
// link cut past the participant lease loses it), or neither.
struct AgentReturn {
  ActionId current{0};               // under way now (0: idle)
  std::optional<ActionReport> last;  // its latest end of action
  // A new process: `last` is from its record (written before each report
  // leaves), and an action not ended there was never ended.
  bool restarted{false};
};

}  // namespace mhm::core
