#include "mhm/manager_dds/store_bridge.hpp"

#include <spdlog/spdlog.h>

#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/convert.hpp"

namespace mhm::manager_dds {

std::variant<StoreStart, store::StoreError> open_store(const std::string& path, const core::PlantConfig& cfg) {
  auto opened = store::Store::open(path, cfg);
  if (auto* e = std::get_if<store::StoreError>(&opened)) return *e;
  StoreStart start{std::move(std::get<std::unique_ptr<store::Store>>(opened)), std::nullopt};
  auto loaded = start.store->load();
  if (auto* e = std::get_if<store::StoreError>(&loaded)) return *e;
  if (auto* s = std::get_if<core::PersistedState>(&loaded)) start.stored = std::move(*s);
  return start;
}

std::optional<std::string> AgentTruth::saw(const wire::AgentStatus& status) {
  wire::AgentRef ref;
  ref.kind(status.kind());
  ref.index(status.index());
  const auto agent = wire::from_wire(ref, cfg_);
  const auto* id = wire::value(agent);
  if (!id) return wire::error(agent);
  // Checked now, so that truth() only ever adopts statuses that fit.
  core::PlantState probe = core::PlantState::empty(cfg_);
  if (auto why = wire::adopt_status(status, cfg_, probe)) return why;
  latest_[*id] = status;
  return std::nullopt;
}

bool AgentTruth::settled() const {
  if (!complete()) return false;
  for (const auto& [agent, status] : latest_)
    if (status.state() == static_cast<std::uint8_t>(wire::AgentState::Busy)) return false;
  return true;
}

namespace {

// adopt_status leaves connections to the manager; a restart must know which
// the matrix really holds (a disconnect may have ended after the crash).
void adopt_connections(const wire::AgentStatus& matrix, core::PlantState& t) {
  const auto& want = matrix.contents();
  for (int post = 0; post < t.posts() && post < static_cast<int>(want.size()); ++post) {
    const int is = t.post_player(post);
    const int should = want[static_cast<std::size_t>(post)];
    if (is == should || should < -1 || should >= t.players()) continue;
    core::Action a;
    a.agent = core::switching_matrix();
    a.post = post;
    if (is >= 0) {
      a.kind = core::ActionKind::Disconnect;
      a.player = is;
      (void)t.apply(a);
    }
    if (should >= 0) {
      a.kind = core::ActionKind::Connect;
      a.player = should;
      (void)t.apply(a);
    }
  }
}

}  // namespace

core::PlantState AgentTruth::truth(const core::PlantState& base) const {
  core::PlantState t = base;
  for (const auto& [agent, status] : latest_) {
    if (auto why = wire::adopt_status(status, cfg_, t))
      spdlog::warn("status of {} not adopted: {}", core::to_string(agent), *why);
    if (agent.kind == core::AgentKind::SwitchingMatrix) adopt_connections(status, t);
  }
  return t;
}

}  // namespace mhm::manager_dds
