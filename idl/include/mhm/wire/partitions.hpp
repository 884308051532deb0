#pragma once
// Agent traffic (commands, reports, agent statuses) is split by DDS
// PARTITION, one per agent named as the agent ("linear_element/2"), so a
// sample reaches only the processes that act on it. Broadcast, every
// command and every report woke all 22 agent processes; on a small
// controller host that queueing, not the manager's work (about 10 us a
// decision), was most of the dispatch latency (docs/RESULTS.md, "Over DDS").
//
// Who hears what, from the physical interlocks and hand-offs:
// - commands: each agent its own; a linear element also the carousel's
//   (a rotation under an engaged gripper is refused), the carousel every
//   linear element's (a pick or place at a slot holds the carousel still);
// - reports and statuses (each agent mirrors the parts of the plant its
//   checks read): a linear element those of every linear element and the
//   carousel (slot contents, angle) and of its column's players (trays);
//   a player its column's linear element (its tray); the carousel every
//   linear element; the switching matrix nobody's;
// - the manager, and tools that watch the whole plant, every partition.

#include <string>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/types.hpp"

namespace mhm::wire {

// Every agent partition (a reader's wildcard).
inline const std::vector<std::string> kEveryAgent{"*"};

// Every agent's partition by name (a writer cannot use the wildcard): what
// a stand-in manager writes commands in.
std::vector<std::string> every_agent_partition(const core::PlantConfig& cfg);
// The partition an agent writes its reports and statuses in, and the one
// its commands are written in.
std::vector<std::string> partition_of(core::AgentId agent);
// The partitions whose commands `agent` reads: its own and its interlock peers'.
std::vector<std::string> command_partitions(core::AgentId agent, const core::PlantConfig& cfg);
// The partitions whose reports and statuses `agent` mirrors (its own excluded).
std::vector<std::string> peer_partitions(core::AgentId agent, const core::PlantConfig& cfg);

}  // namespace mhm::wire
