#include "mhm/manager_dds/store_bridge.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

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
  const std::uint64_t ends = status.actions_done() + status.actions_failed();
  auto [counted, first] = ends_counted_.try_emplace(*id, ends);
  if (!first && ends < counted->second) restarted_.insert(*id);
  counted->second = ends;
  return std::nullopt;
}

core::AgentReturn AgentTruth::take_return(core::AgentId agent) {
  core::AgentReturn back;
  back.restarted = restarted_.erase(agent) > 0;
  const auto it = latest_.find(agent);
  if (it == latest_.end()) return back;
  back.current = it->second.current_action();
  if (it->second.last_report().action().action_id() != 0) {
    const auto converted = wire::from_wire(it->second.last_report(), cfg_);
    if (const auto* r = wire::value(converted)) back.last = r->report;
  }
  return back;
}

bool AgentTruth::settled() const {
  if (!complete()) return false;
  for (const auto& [agent, status] : latest_)
    if (status.state() == static_cast<std::uint8_t>(wire::AgentState::Busy)) return false;
  return true;
}

void AgentTruth::ended(core::AgentId agent, core::ActionId id) {
  auto& ids = ended_[agent];
  ids.push_back(id);
  // An agent runs one action at a time: a status is behind by one or two.
  if (ids.size() > 8) ids.pop_front();
}

std::set<core::AgentId> AgentTruth::behind() const {
  std::set<core::AgentId> out;
  for (const auto& [agent, status] : latest_) {
    const auto ids = ended_.find(agent);
    if (status.current_action() == 0 || ids == ended_.end()) continue;
    if (std::find(ids->second.begin(), ids->second.end(), status.current_action()) != ids->second.end())
      out.insert(agent);
  }
  return out;
}

core::PlantState AgentTruth::truth(const core::PlantState& base, const std::set<core::AgentId>& skip) const {
  core::PlantState t = base;
  for (const auto& [agent, status] : latest_) {
    if (skip.count(agent) > 0) continue;
    if (auto why = wire::adopt_status(status, cfg_, t))
      spdlog::warn("status of {} not adopted: {}", core::to_string(agent), *why);
  }
  return t;
}

}  // namespace mhm::manager_dds
