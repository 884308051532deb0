#include "mhm/wire/convert.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace mhm::wire {

namespace {

std::string in_range_text(const char* what, long v, long lo, long hi) {
  return std::string(what) + " " + std::to_string(v) + " is out of range (" + std::to_string(lo) + ".." +
         std::to_string(hi) + ")";
}

bool within(long v, long lo, long hi) { return v >= lo && v <= hi; }

// -1 (none) or a valid index below `count`.
std::optional<std::string> optional_index(const char* what, long v, long count) {
  if (v == -1 || within(v, 0, count - 1)) return std::nullopt;
  return in_range_text(what, v, -1, count - 1);
}

// Linear-element levels: shelves, player levels and the carousel port.
std::pair<long, long> level_bounds(const core::PlantConfig& cfg) {
  long lo = std::min(0, cfg.column.carousel_level);
  long hi = cfg.column.shelves - 1;
  for (int l : cfg.column.player_levels) {
    lo = std::min<long>(lo, l);
    hi = std::max<long>(hi, l);
  }
  return {lo, hi};
}

// One past the last enumerator of each core enum.
constexpr int kAgentKinds = static_cast<int>(core::AgentKind::SwitchingMatrix) + 1;
constexpr int kPlaceKinds = static_cast<int>(core::PlaceKind::Player) + 1;
constexpr int kActionKinds = static_cast<int>(core::ActionKind::Disconnect) + 1;
constexpr int kRequestStates = static_cast<int>(core::RequestState::Failed) + 1;

}  // namespace

AgentRef to_wire(core::AgentId a) {
  AgentRef w;
  w.kind(static_cast<uint8_t>(a.kind));
  w.index(a.index);
  return w;
}

Checked<core::AgentId> from_wire(const AgentRef& a, const core::PlantConfig& cfg) {
  if (a.kind() >= kAgentKinds) return "agent kind " + std::to_string(a.kind()) + " is unknown";
  const auto kind = static_cast<core::AgentKind>(a.kind());
  long count = 1;
  if (kind == core::AgentKind::LinearElement) count = cfg.columns;
  if (kind == core::AgentKind::Player) count = cfg.players();
  if (!within(a.index(), 0, count - 1)) return in_range_text("agent index", a.index(), 0, count - 1);
  return core::AgentId{kind, a.index()};
}

PlaceRef to_wire(const core::Place& p) {
  PlaceRef w;
  w.kind(static_cast<uint8_t>(p.kind));
  w.column(p.column);
  w.index(p.index);
  return w;
}

Checked<core::Place> from_wire(const PlaceRef& p, const core::PlantConfig& cfg) {
  if (p.kind() >= kPlaceKinds) return "place kind " + std::to_string(p.kind()) + " is unknown";
  const core::Place out{static_cast<core::PlaceKind>(p.kind()), p.column(), p.index()};
  const bool column_ok = within(p.column(), 0, cfg.columns - 1);
  switch (out.kind) {
    case core::PlaceKind::None:
      return out;
    case core::PlaceKind::Shelf:
      if (!column_ok) return in_range_text("shelf column", p.column(), 0, cfg.columns - 1);
      if (!within(p.index(), 0, cfg.column.shelves - 1))
        return in_range_text("shelf level", p.index(), 0, cfg.column.shelves - 1);
      return out;
    case core::PlaceKind::Gripper:
      if (!column_ok) return in_range_text("gripper column", p.column(), 0, cfg.columns - 1);
      return out;
    case core::PlaceKind::CarouselSlot:
      if (!within(p.index(), 0, cfg.carousel.slots - 1))
        return in_range_text("carousel slot", p.index(), 0, cfg.carousel.slots - 1);
      return out;
    case core::PlaceKind::Player:
      if (!within(p.index(), 0, cfg.players() - 1)) return in_range_text("player", p.index(), 0, cfg.players() - 1);
      if (p.column() != cfg.column_of_player(p.index()))
        return "player " + std::to_string(p.index()) + " is not in column " + std::to_string(p.column());
      return out;
  }
  return "place kind " + std::to_string(p.kind()) + " is unknown";
}

Command to_wire(const core::Action& a) {
  Command c;
  c.action_id(a.id);
  c.agent(to_wire(a.agent));
  c.kind(static_cast<uint8_t>(a.kind));
  c.level(a.level);
  c.place(to_wire(a.place));
  c.angle_deg(a.angle_deg);
  c.disc(a.disc);
  c.player(a.player);
  c.post(a.post);
  c.estimate_us(a.estimate);
  std::vector<core::ActionId> causes = a.causes;
  if (causes.size() > kMaxCauses) {
    std::sort(causes.begin(), causes.end());
    causes.erase(causes.begin(), causes.end() - static_cast<std::ptrdiff_t>(kMaxCauses));
  }
  c.causes(std::vector<uint64_t>(causes.begin(), causes.end()));
  return c;
}

Checked<core::Action> from_wire(const Command& c, const core::PlantConfig& cfg) {
  core::Action a;
  a.id = c.action_id();
  const auto agent = from_wire(c.agent(), cfg);
  if (!value(agent)) return "command " + std::to_string(c.action_id()) + ": " + error(agent);
  a.agent = *value(agent);
  if (c.kind() >= kActionKinds)
    return "command " + std::to_string(c.action_id()) + ": action kind " + std::to_string(c.kind()) + " is unknown";
  a.kind = static_cast<core::ActionKind>(c.kind());
  const auto place = from_wire(c.place(), cfg);
  if (!value(place)) return "command " + std::to_string(c.action_id()) + ": " + error(place);
  a.place = *value(place);

  std::optional<std::string> problem;
  if (a.agent.kind == core::AgentKind::LinearElement) {
    const auto [lo, hi] = level_bounds(cfg);
    if (!within(c.level(), lo, hi)) problem = in_range_text("level", c.level(), lo, hi);
  }
  if (!problem && !std::isfinite(c.angle_deg())) problem = "angle is not a finite number";
  if (!problem) problem = optional_index("disc", c.disc(), cfg.discs);
  if (!problem) problem = optional_index("player", c.player(), cfg.players());
  if (!problem) problem = optional_index("post", c.post(), cfg.posts);
  if (!problem && c.estimate_us() < 0) problem = "estimate is negative";
  if (!problem && c.causes().size() > kMaxCauses)
    problem = std::to_string(c.causes().size()) + " causes, at most " + std::to_string(kMaxCauses);
  for (std::size_t i = 0; !problem && i < c.causes().size(); ++i)
    if (c.causes()[i] == 0 || c.causes()[i] == c.action_id())
      problem = "cause " + std::to_string(c.causes()[i]) + " is not another action";
  if (problem) return "command " + std::to_string(c.action_id()) + ": " + *problem;

  a.level = c.level();
  a.angle_deg = c.angle_deg();
  a.disc = c.disc();
  a.player = c.player();
  a.post = c.post();
  a.estimate = c.estimate_us();
  a.causes.assign(c.causes().begin(), c.causes().end());
  return a;
}

Report to_wire(const core::Action& a, const core::ActionReport& r) {
  Report w;
  w.action(to_wire(a));
  w.ok(r.ok);
  w.reason(r.reason.substr(0, 256));
  return w;
}

Checked<ReceivedReport> from_wire(const Report& r, const core::PlantConfig& cfg) {
  const auto action = from_wire(r.action(), cfg);
  if (!value(action)) return "report: " + error(action);
  ReceivedReport out;
  out.action = *value(action);
  out.report.id = out.action.id;
  out.report.agent = out.action.agent;
  out.report.ok = r.ok();
  out.report.reason = r.reason().to_string();
  return out;
}

RequestStatus to_wire(const core::RequestStatus& s) {
  RequestStatus w;
  w.id(s.id);
  w.user(s.user.substr(0, 64));
  w.post(s.post);
  w.disc(s.disc);
  w.state(static_cast<uint8_t>(s.state));
  w.reason(s.reason.substr(0, 256));
  w.player(s.player);
  w.accepted_at_us(s.accepted_at);
  w.playing_at_us(s.playing_at);
  w.changed_at_us(s.changed_at);
  return w;
}

Checked<core::RequestStatus> from_wire(const RequestStatus& s, const core::PlantConfig& cfg) {
  const std::string where = "request " + std::to_string(s.id()) + ": ";
  if (s.state() >= kRequestStates) return where + "state " + std::to_string(s.state()) + " is unknown";
  std::optional<std::string> problem = optional_index("disc", s.disc(), cfg.discs);
  if (!problem) problem = optional_index("post", s.post(), cfg.posts);
  if (!problem) problem = optional_index("player", s.player(), cfg.players());
  if (problem) return where + *problem;
  core::RequestStatus out;
  out.id = s.id();
  out.user = s.user().to_string();
  out.post = s.post();
  out.disc = s.disc();
  out.state = static_cast<core::RequestState>(s.state());
  out.reason = s.reason().to_string();
  out.player = s.player();
  out.accepted_at = s.accepted_at_us();
  out.playing_at = s.playing_at_us();
  out.changed_at = s.changed_at_us();
  return out;
}

}  // namespace mhm::wire
