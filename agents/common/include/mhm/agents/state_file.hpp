#pragma once
// The simulated hardware's own record: real hardware knows what
// its gripper holds and where it stands after a power cycle; a simulated
// agent killed with SIGKILL would not. With --state-file the agent writes its
// own part of the plant after every change and reads it back at start,
// with its latest end of action; the record is written before the report
// leaves, so a restart never reads a record behind what the manager heard.

#include <optional>
#include <string>

#include "mhm/core/config.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/types.hpp"

namespace mhm::agents {

// Writes `status` (the agent's own part) to `path` atomically (a whole file
// or the previous one). False when it cannot be written.
bool save_state(const std::string& path, const wire::AgentStatus& status);

// True when the two statuses hold the same record (what save_state writes):
// a status that changed only in its activity or matches needs no new file.
bool same_record(const wire::AgentStatus& a, const wire::AgentStatus& b);

// Reads the file back into `truth`, and into `record` the latest end of
// action the agent reported (so a restarted agent still tells how its last
// action ended), its hand-offs and the latest action at each of its hand-off
// places (so it neither misses nor replays a peer's hand-off). nullopt when
// there is no file (a first start); an error text when it cannot be used
// (then nothing is changed).
std::optional<std::string> load_state(const std::string& path, core::AgentId agent, const core::PlantConfig& cfg,
                                      core::PlantState& truth, wire::AgentActivity& record, bool& loaded);

}  // namespace mhm::agents
