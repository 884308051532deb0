#pragma once
// Every DDS topic name of mhm, in one place (after Open-RMF's StandardNames).

namespace mhm::wire::topics {

inline constexpr const char* kCommand = "mhm/command";               // Command: manager -> agents
inline constexpr const char* kReport = "mhm/report";                 // Report: agents -> manager, peers
inline constexpr const char* kAgentStatus = "mhm/agent_status";      // AgentStatus, keyed by agent
inline constexpr const char* kUserRequest = "mhm/user_request";      // UserRequest: clients -> manager
inline constexpr const char* kHint = "mhm/hint";                     // Hint: clients -> manager
inline constexpr const char* kUserReply = "mhm/user_reply";          // UserReply: manager -> clients
inline constexpr const char* kRequestStatus = "mhm/request_status";  // RequestStatus, keyed by request
inline constexpr const char* kPlantState = "mhm/plant_state";        // PlantSnapshot

}  // namespace mhm::wire::topics
