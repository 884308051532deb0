#include "mhm/wire/partitions.hpp"

namespace mhm::wire {

using core::AgentId;
using core::AgentKind;

std::vector<std::string> partition_of(AgentId agent) { return {core::to_string(agent)}; }

namespace {

void add_linear_elements(std::vector<std::string>& out, const core::PlantConfig& cfg, AgentId except) {
  for (int c = 0; c < cfg.columns; ++c)
    if (core::linear_element(c) != except) out.push_back(core::to_string(core::linear_element(c)));
}

}  // namespace

std::vector<std::string> every_agent_partition(const core::PlantConfig& cfg) {
  std::vector<std::string> out;
  add_linear_elements(out, cfg, core::carousel());
  out.push_back(core::to_string(core::carousel()));
  for (int p = 0; p < cfg.players(); ++p) out.push_back(core::to_string(core::player(p)));
  out.push_back(core::to_string(core::switching_matrix()));
  return out;
}

std::vector<std::string> command_partitions(AgentId agent, const core::PlantConfig& cfg) {
  std::vector<std::string> out = partition_of(agent);
  if (agent.kind == AgentKind::LinearElement) out.push_back(core::to_string(core::carousel()));
  if (agent.kind == AgentKind::Carousel) add_linear_elements(out, cfg, agent);
  return out;
}

std::vector<std::string> peer_partitions(AgentId agent, const core::PlantConfig& cfg) {
  std::vector<std::string> out;
  switch (agent.kind) {
    case AgentKind::LinearElement:
      add_linear_elements(out, cfg, agent);
      out.push_back(core::to_string(core::carousel()));
      for (int k = 0; k < cfg.players_per_column(); ++k)
        out.push_back(core::to_string(core::player(agent.index * cfg.players_per_column() + k)));
      break;
    case AgentKind::Player:
      out.push_back(core::to_string(core::linear_element(cfg.column_of_player(agent.index))));
      break;
    case AgentKind::Carousel:
      add_linear_elements(out, cfg, agent);
      break;
    case AgentKind::SwitchingMatrix:
      break;
  }
  return out;
}

}  // namespace mhm::wire
