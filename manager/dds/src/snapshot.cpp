#include "mhm/manager_dds/snapshot.hpp"

#include "mhm/wire/convert.hpp"

namespace mhm::manager_dds {
std::vector<core::AgentId> all_agents(const core::PlantConfig& cfg) {
  std::vector<core::AgentId> agents;
  for (int c = 0; c < cfg.columns; ++c) agents.push_back(core::linear_element(c));
  agents.push_back(core::carousel());
  for (int p = 0; p < cfg.players(); ++p) agents.push_back(core::player(p));
  agents.push_back(core::switching_matrix());
  return agents;
}

wire::PlantSnapshot make_snapshot(const core::Manager& manager, core::TimeUs now) {
  const core::ManagerSnapshot counts = manager.snapshot();
  wire::PlantSnapshot s;
  s.time_us(now);
  s.queued(counts.queued);
  s.playing(counts.playing);
  s.served(counts.served);
  s.ended(counts.ended);
  s.wait_mean_s(counts.wait_mean_s);
  s.net_actions(static_cast<std::uint32_t>(counts.net_actions));
  s.in_flight(static_cast<std::uint32_t>(counts.in_flight));
  for (const core::AgentId a : all_agents(manager.config())) {
    if (!manager.agent_in_service(a)) s.out_of_service().push_back(wire::to_wire(a));
  }
  const core::PlantState& state = manager.current_state();
  s.disc_place().reserve(static_cast<std::size_t>(state.discs()));
  for (core::DiscId d = 0; d < state.discs(); ++d) s.disc_place().push_back(wire::to_wire(state.where(d)));
  s.posts(manager.config().posts);
  return s;
}

}  // namespace mhm::manager_dds
