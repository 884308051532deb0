#include "mhm/manager_dds/snapshot.hpp"

#include <algorithm>

#include "mhm/wire/convert.hpp"

namespace mhm::manager_dds {

namespace {
// As many as the snapshot's queue_head holds (mhm.idl).
constexpr std::size_t kQueueHead = 8;
}  // namespace

std::vector<core::AgentId> all_agents(const core::PlantConfig& cfg) {
  std::vector<core::AgentId> agents;
  for (int c = 0; c < cfg.columns; ++c) agents.push_back(core::linear_element(c));
  agents.push_back(core::carousel());
  for (int p = 0; p < cfg.players(); ++p) agents.push_back(core::player(p));
  agents.push_back(core::switching_matrix());
  return agents;
}

wire::PlantSnapshot make_snapshot(const core::Manager& manager, core::TimeUs now,
                                  const std::function<std::optional<std::string>(core::AgentId)>& starting) {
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
    if (manager.agent_in_service(a)) continue;
    s.out_of_service().push_back(wire::to_wire(a));
    const auto why = starting ? starting(a) : std::nullopt;
    s.out_of_service_why().push_back(why.value_or(manager.agent_out_of_service_why(a)).substr(0, 160));
  }
  const core::PlantState& state = manager.current_state();
  s.disc_place().reserve(static_cast<std::size_t>(state.discs()));
  for (core::DiscId d = 0; d < state.discs(); ++d) s.disc_place().push_back(wire::to_wire(state.where(d)));
  s.posts(manager.config().posts);
  for (int c = 0; c < manager.config().columns; ++c) s.gripper_level().push_back(state.gripper_level(c));
  s.player_post().assign(static_cast<std::size_t>(state.players()), -1);
  for (int p = 0; p < state.players(); ++p) s.player_mode().push_back(static_cast<std::uint8_t>(state.player_mode(p)));
  for (core::PostId q = 0; q < state.posts(); ++q) {
    const int p = state.post_player(q);
    if (p >= 0 && p < state.players()) s.player_post()[static_cast<std::size_t>(p)] = q;
  }
  // Longest waiting first; a request playing waits no more.
  std::vector<core::RequestStatus> waiting;
  for (auto& r : manager.requests())
    if (r.state != core::RequestState::Playing) waiting.push_back(std::move(r));
  const std::size_t head = std::min<std::size_t>(waiting.size(), kQueueHead);
  std::partial_sort(waiting.begin(), waiting.begin() + static_cast<std::ptrdiff_t>(head), waiting.end(),
                    [](const core::RequestStatus& a, const core::RequestStatus& b) {
                      return a.accepted_at != b.accepted_at ? a.accepted_at < b.accepted_at : a.id < b.id;
                    });
  for (std::size_t i = 0; i < head; ++i) s.queue_head().push_back(wire::to_wire(waiting[i]));
  return s;
}

}  // namespace mhm::manager_dds
