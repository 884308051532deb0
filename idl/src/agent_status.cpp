#include "mhm/wire/agent_status.hpp"

#include <algorithm>

namespace mhm::wire {

namespace {

using core::AgentKind;
using core::DiscId;
using core::PlayerMode;

std::vector<int32_t> column_shelves(int column, const core::PlantState& truth) {
  const int n = std::min<int>(truth.shelves_per_column(), static_cast<int>(kMaxStatusContents));
  std::vector<int32_t> out;
  for (int l = 0; l < n; ++l) out.push_back(truth.shelf(column, l));
  return out;
}

std::vector<int32_t> carousel_slots(const core::PlantState& truth) {
  std::vector<int32_t> out;
  for (int s = 0; s < truth.slots(); ++s) out.push_back(truth.slot(s));
  return out;
}

std::vector<int32_t> matrix_posts(const core::PlantState& truth) {
  const int n = std::min<int>(truth.posts(), static_cast<int>(kMaxStatusContents));
  std::vector<int32_t> out;
  for (int p = 0; p < n; ++p) out.push_back(truth.post_player(p));
  return out;
}

bool disc_or_none(int32_t d, const core::PlantConfig& cfg) { return d == core::kNoDisc || (d >= 0 && d < cfg.discs); }

bool all_discs(const std::vector<int32_t>& v, const core::PlantConfig& cfg) {
  return std::all_of(v.begin(), v.end(), [&](int32_t d) { return disc_or_none(d, cfg); });
}

// The owner's word for one place. When it says empty, the disc the mirror
// had there is nowhere until another owner reports it.
void set_place(DiscId now_there, DiscId owner_says, const core::Place& place, core::PlantState& truth) {
  if (owner_says != core::kNoDisc) {
    truth.put(owner_says, place);
  } else if (now_there != core::kNoDisc) {
    truth.put(now_there, core::Place{});
  }
}

std::optional<std::string> adopt_linear_element(const AgentStatus& s, int column, const core::PlantConfig& cfg,
                                                core::PlantState& truth) {
  const auto& shelves = s.contents();
  if (shelves.size() != static_cast<std::size_t>(std::min<int>(cfg.column.shelves, kMaxStatusContents)))
    return "linear element status has " + std::to_string(shelves.size()) + " shelves";
  if (!all_discs(shelves, cfg) || !disc_or_none(s.holding(), cfg)) return "linear element status names unknown discs";
  for (std::size_t l = 0; l < shelves.size(); ++l) {
    const auto level = static_cast<int>(l);
    set_place(truth.shelf(column, level), shelves[l], core::shelf_place(column, level), truth);
  }
  set_place(truth.gripper(column), s.holding(), core::gripper_place(column), truth);
  truth.set_gripper_level(column, s.level());
  return std::nullopt;
}

std::optional<std::string> adopt_carousel(const AgentStatus& s, const core::PlantConfig& cfg, core::PlantState& truth) {
  const auto& slots = s.contents();
  if (slots.size() != static_cast<std::size_t>(cfg.carousel.slots))
    return "carousel status has " + std::to_string(slots.size()) + " slots";
  if (!all_discs(slots, cfg)) return "carousel status names unknown discs";
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const auto slot = static_cast<int>(i);
    set_place(truth.slot(slot), slots[i], core::slot_place(slot), truth);
  }
  truth.set_carousel_angle(s.angle_deg());
  return std::nullopt;
}

std::optional<std::string> adopt_player(const AgentStatus& s, int player, const core::PlantConfig& cfg,
                                        core::PlantState& truth) {
  const auto& c = s.contents();
  if (c.size() != 2 || !disc_or_none(c[0], cfg) || c[1] < 0 || c[1] > static_cast<int>(PlayerMode::Playing))
    return "player status is not [disc, mode]";
  set_place(truth.player_disc(player), c[0], core::player_place(cfg.column_of_player(player), player), truth);
  truth.set_player_mode(player, static_cast<PlayerMode>(c[1]));
  return std::nullopt;
}

// The matrix's connections: a restarted manager (or the matrix after its own
// restart, from --state-file) must know which posts really are connected.
std::optional<std::string> adopt_matrix(const AgentStatus& s, const core::PlantConfig& cfg, core::PlantState& truth) {
  const auto& c = s.contents();
  if (c.size() > static_cast<std::size_t>(cfg.posts)) return "switching matrix status has more posts than the plant";
  for (const int32_t p : c)
    if (p < -1 || p >= cfg.players()) return "switching matrix status names an unknown player";
  for (int post = 0; post < static_cast<int>(c.size()); ++post) {
    const int is = truth.post_player(post);
    const int should = c[static_cast<std::size_t>(post)];
    if (is == should) continue;
    core::Action a;
    a.agent = core::switching_matrix();
    a.post = post;
    if (is >= 0) {
      a.kind = core::ActionKind::Disconnect;
      a.player = is;
      (void)truth.apply(a);
    }
    if (should >= 0) {
      a.kind = core::ActionKind::Connect;
      a.player = should;
      (void)truth.apply(a);
    }
  }
  return std::nullopt;
}

}  // namespace

AgentStatus status_of(core::AgentId agent, const core::PlantState& truth, const AgentActivity& activity) {
  AgentStatus s;
  s.kind(static_cast<uint8_t>(agent.kind));
  s.index(agent.index);
  s.state(static_cast<uint8_t>(activity.state));
  s.current_action(activity.current_action);
  s.actions_done(activity.actions_done);
  s.actions_failed(activity.actions_failed);
  s.last_report(activity.last_report);
  s.handoffs(activity.handoffs);
  s.place_actions(activity.place_actions);
  // Who commands us (a manager) first, so peers never crowd it out; the
  // bound is more than 8 peers and the participants killed within a
  // participant lease.
  for (const bool managers : {true, false}) {
    for (const auto& [p, m] : activity.matched) {
      if ((m.command_writers > 0) != managers || m == Matched{}) continue;
      if (s.matched().size() == kMaxStatusMatched) break;
      EndpointMatch e;
      std::copy(std::begin(p.value), std::end(p.value), e.participant().begin());
      e.command_writers(m.command_writers);
      e.report_readers(m.report_readers);
      e.report_writers(m.report_writers);
      s.matched().push_back(e);
    }
  }
  s.level(0);
  s.holding(core::kNoDisc);
  s.angle_deg(0.0);
  switch (agent.kind) {
    case AgentKind::LinearElement:
      s.level(truth.gripper_level(agent.index));
      s.holding(truth.gripper(agent.index));
      s.contents(column_shelves(agent.index, truth));
      break;
    case AgentKind::Carousel:
      s.angle_deg(truth.carousel_angle());
      s.contents(carousel_slots(truth));
      break;
    case AgentKind::Player:
      s.contents({truth.player_disc(agent.index), static_cast<int32_t>(truth.player_mode(agent.index))});
      break;
    case AgentKind::SwitchingMatrix:
      s.contents(matrix_posts(truth));
      break;
  }
  return s;
}

std::optional<std::string> adopt_status(const AgentStatus& status, const core::PlantConfig& cfg,
                                        core::PlantState& truth) {
  AgentRef ref;
  ref.kind(status.kind());
  ref.index(status.index());
  const auto agent = from_wire(ref, cfg);
  if (!value(agent)) return "status: " + error(agent);
  const core::AgentId id = *value(agent);
  switch (id.kind) {
    case AgentKind::LinearElement:
      return adopt_linear_element(status, id.index, cfg, truth);
    case AgentKind::Carousel:
      return adopt_carousel(status, cfg, truth);
    case AgentKind::Player:
      return adopt_player(status, id.index, cfg, truth);
    case AgentKind::SwitchingMatrix:
      return adopt_matrix(status, cfg, truth);
  }
  return std::nullopt;
}

Matched matched_of(const AgentStatus& status, const Participant& p) {
  const MatchedBy all = matches_of(status);
  const auto it = all.find(p);
  return it == all.end() ? Matched{} : it->second;
}

MatchedBy matches_of(const AgentStatus& status) {
  MatchedBy out;
  for (const EndpointMatch& e : status.matched()) {
    Participant p;
    std::copy(e.participant().begin(), e.participant().end(), std::begin(p.value));
    out[p] = Matched{e.command_writers(), e.report_readers(), e.report_writers()};
  }
  return out;
}

}  // namespace mhm::wire
