// mhm_switching_matrix: one agent process (see agents/common).
#include "mhm/agents/agent.hpp"

int main(int argc, char** argv) { return mhm::agents::agent_main(argc, argv, mhm::core::AgentKind::SwitchingMatrix); }
