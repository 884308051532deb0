#include "mhm/core/types.hpp"

#include <array>
#include <charconv>
#include <string_view>

namespace mhm::core {
namespace {

// Agent kinds by name; the short alias "le" is what operators type.
struct AgentName {
  AgentKind kind;
  std::string_view name;
  bool indexed;  // a linear element or a player carries an index
};

constexpr std::array kAgentNames{
    AgentName{AgentKind::LinearElement, "linear_element", true},
    AgentName{AgentKind::LinearElement, "le", true},
    AgentName{AgentKind::Carousel, "carousel", false},
    AgentName{AgentKind::Player, "player", true},
    AgentName{AgentKind::SwitchingMatrix, "switching_matrix", false},
};

const AgentName& canonical_name(AgentKind kind) {
  for (const auto& n : kAgentNames) {
    if (n.kind == kind) return n;  // the first entry of a kind is its canonical name
  }
  return kAgentNames.front();
}

bool parse_index(std::string_view text, std::int32_t& out) {
  if (text.empty()) return false;
  std::int32_t value = 0;
  const auto* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || value < 0) return false;
  out = value;
  return true;
}

}  // namespace

std::string to_string(AgentId a) {
  const auto& n = canonical_name(a.kind);
  std::string text{n.name};
  if (n.indexed) text += "/" + std::to_string(a.index);
  return text;
}

bool parse_agent(const std::string& text, AgentId& out) {
  const std::string_view view{text};
  const auto slash = view.find('/');
  const auto head = view.substr(0, slash);
  for (const auto& n : kAgentNames) {
    if (n.name != head) continue;
    if (!n.indexed) {
      if (slash != std::string_view::npos) return false;
      out = AgentId{n.kind, 0};
      return true;
    }
    std::int32_t index = 0;
    if (slash == std::string_view::npos || !parse_index(view.substr(slash + 1), index)) return false;
    out = AgentId{n.kind, index};
    return true;
  }
  return false;
}

std::string to_string(const Place& p) {
  switch (p.kind) {
    case PlaceKind::Shelf:
      return "shelf " + std::to_string(p.column) + "/" + std::to_string(p.index);
    case PlaceKind::Gripper:
      return "gripper " + std::to_string(p.column);
    case PlaceKind::CarouselSlot:
      return "carousel slot " + std::to_string(p.index);
    case PlaceKind::Player:
      return "player " + std::to_string(p.index);
    case PlaceKind::None:
      break;
  }
  return "nowhere";
}

const char* to_string(ActionKind k) {
  switch (k) {
    case ActionKind::Move:
      return "move";
    case ActionKind::Pick:
      return "pick";
    case ActionKind::Place:
      return "place";
    case ActionKind::Rotate:
      return "rotate";
    case ActionKind::Load:
      return "load";
    case ActionKind::Play:
      return "play";
    case ActionKind::Eject:
      return "eject";
    case ActionKind::Connect:
      return "connect";
    case ActionKind::Disconnect:
      return "disconnect";
  }
  return "unknown";
}

}  // namespace mhm::core
