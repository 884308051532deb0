#include "mhm/core/reconciler.hpp"

namespace mhm::core {

namespace {

const char* mode_name(PlayerMode m) {
  switch (m) {
    case PlayerMode::Empty:
      return "empty";
    case PlayerMode::Tray:
      return "on the tray";
    case PlayerMode::Loaded:
      return "loaded";
    case PlayerMode::Playing:
      return "playing";
  }
  return "?";
}

// What an audit finds for one disc, nullopt when its record is right. A repair
// makes the record the agents' place, uncertain exactly when no agent has it.
std::optional<AuditDifference::Kind> audit_finding(const Place& manager, const Place& agents, bool uncertain) {
  if (agents.kind == PlaceKind::None) return AuditDifference::Kind::Missing;
  if (uncertain) return AuditDifference::Kind::Found;
  if (manager != agents) return AuditDifference::Kind::Moved;
  return std::nullopt;
}

}  // namespace

Reconciler::Reconciler(PlantState& current, Plan& plan, FaultPolicy& faults, ManagerOutputs& out)
    : current_(current), plan_(plan), faults_(faults), out_(out) {}

// Adopts the agents' truth wholesale (no action is in flight at a restart).
void Reconciler::adopt(const PlantState& truth, TimeUs now) {
  for (DiscId d = 0; d < current_.discs(); ++d) {
    const Place was = current_.where(d);
    const Place is = truth.where(d);
    faults_.set_uncertain(d, is.kind == PlaceKind::None);
    if (was != is) {
      out_.note(now, "disc " + std::to_string(d) + " was at " + to_string(was) + ", agents say " + to_string(is));
      out_.disc_moved(d, is);
    }
  }
  current_ = truth;
  plan_.rebase();
}

std::set<DiscId> Reconciler::discs_in_flight() const {
  std::set<DiscId> out_discs;
  for (const auto& [id, n] : plan_.net().nodes()) {
    if (n.state != NodeState::Sent) continue;
    if (n.action.disc != kNoDisc) out_discs.insert(n.action.disc);
    if (n.action.agent.kind == AgentKind::Player) {
      const DiscId d = current_.player_disc(n.action.agent.index);
      if (d != kNoDisc) out_discs.insert(d);
    }
  }
  return out_discs;
}

AuditReport Reconciler::audit(const PlantState& truth, bool repair, TimeUs now) {
  AuditReport report;
  const std::set<DiscId> moving = discs_in_flight();
  for (DiscId d = 0; d < current_.discs() && d < truth.discs(); ++d) {
    if (moving.contains(d)) {
      report.skipped.push_back(d);
      continue;
    }
    const Place m = current_.where(d);
    const Place a = truth.where(d);
    const bool idle_player =
        a.kind == PlaceKind::Player && !plan_.player_has_work(a.index, a.index / current_.players_per_column());
    if (const auto kind = audit_finding(m, a, faults_.uncertain(d))) {
      report.differences.push_back({.disc = d, .manager = m, .agents = a, .kind = *kind});
    } else if (idle_player && current_.player_mode(a.index) != truth.player_mode(a.index)) {
      report.differences.push_back({.disc = d,
                                    .manager = m,
                                    .agents = a,
                                    .kind = AuditDifference::Kind::Mode,
                                    .manager_mode = current_.player_mode(a.index),
                                    .agents_mode = truth.player_mode(a.index)});
    }
    if (!repair) continue;
    if (m != a) {
      current_.put(d, a);
      out_.disc_moved(d, a);
    }
    faults_.set_uncertain(d, a.kind == PlaceKind::None);
    if (idle_player) current_.set_player_mode(a.index, truth.player_mode(a.index));
  }
  if (repair) {
    report.repaired = true;
    out_.note(now, "audit repaired " + std::to_string(report.differences.size()) + " difference(s)");
    plan_.rebase();
  }
  return report;
}

std::string AuditReport::text() const {
  std::string t;
  for (const AuditDifference& d : differences) {
    t += "disc " + std::to_string(d.disc) + ": ";
    switch (d.kind) {
      case AuditDifference::Kind::Moved:
        t += "manager says " + to_string(d.manager) + ", agents say " + to_string(d.agents);
        break;
      case AuditDifference::Kind::Missing:
        t += "manager says " + to_string(d.manager) + ", no agent has it";
        break;
      case AuditDifference::Kind::Found:
        t += "was uncertain, found at " + to_string(d.agents);
        if (d.manager != d.agents) t += " (manager says " + to_string(d.manager) + ")";
        break;
      case AuditDifference::Kind::Mode:
        t += "in " + to_string(d.agents) + ", manager says " + mode_name(d.manager_mode) + ", the player says " +
             mode_name(d.agents_mode);
        break;
    }
    t += "\n";
  }
  if (differences.empty()) {
    t = "no differences\n";
  } else {
    t += std::to_string(differences.size()) + " difference(s)" + (repaired ? " repaired from the agents' truth" : "") +
         "\n";
  }
  if (!skipped.empty()) t += std::to_string(skipped.size()) + " disc(s) in motion not compared\n";
  return t;
}

}  // namespace mhm::core
