#pragma once
// An agent's own truth as mhm/agent_status carries it, and back. Each agent
// publishes only what it owns:
//   linear element: level, holding, contents = disc per shelf level of its column
//   carousel:       angle_deg, contents = disc per slot
//   player:         contents = [disc, PlayerMode]
//   switching matrix: contents = player per post (-1 none)
// The manager reads it to reconcile (a restart, an audit); an agent that
// starts late reads its peers' to learn the plant.

#include <cstdint>
#include <map>

#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include "mhm/core/plant_state.hpp"
#include "mhm/core/types.hpp"
#include "mhm/wire/convert.hpp"
#include "mhm/wire/matched.hpp"

namespace mhm::wire {

enum class AgentState : std::uint8_t { Idle, Busy, Jammed, OutOfService };

inline constexpr std::size_t kMaxStatusContents = 1024;  // the IDL's sequence bound

using Participant = eprosima::fastrtps::rtps::GuidPrefix_t;
using MatchedBy = std::map<Participant, Matched>;
inline constexpr std::size_t kMaxStatusMatched = 32;   // the IDL's sequence bound
inline constexpr std::size_t kMaxStatusHandoffs = 32;  // the IDL's bound of handoffs and place_actions

struct AgentActivity {
  AgentState state{AgentState::Idle};
  core::ActionId current_action{0};
  std::uint64_t actions_done{0};
  std::uint64_t actions_failed{0};
  Report last_report;  // action_id 0: none yet
  // mhm.idl AgentStatus: a linear element's latest hand-off at each peer's
  // place, and the latest action at each of our own hand-off places.
  std::vector<Report> handoffs;
  std::vector<core::ActionId> place_actions;
  // By participant: managers (command writers) first in a status, then peers.
  MatchedBy matched;
};

// What `status` says its agent matched of participant `p` (nothing if absent).
Matched matched_of(const AgentStatus& status, const Participant& p);
// All of it.
MatchedBy matches_of(const AgentStatus& status);

AgentStatus status_of(core::AgentId agent, const core::PlantState& truth, const AgentActivity& activity);

// Writes the part `status` owns into `truth`. Refuses (and changes nothing) a
// status whose agent, sizes or values do not fit the plant.
std::optional<std::string> adopt_status(const AgentStatus& status, const core::PlantConfig& cfg,
                                        core::PlantState& truth);

}  // namespace mhm::wire
