#pragma once
// What lets mhm_manager lose nothing across a SIGKILL: the store
// opened from --db, and the agents' truth built from their latest statuses
// (transient-local, so a restarted manager receives them again), for the
// restart reconciliation and for `mhmctl audit`.

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "mhm/core/manager.hpp"
#include "mhm/store/store.hpp"
#include "mhm/wire/types.hpp"

namespace mhm::manager_dds {

// The store to run with, and the state to restart from (nullopt: a new store).
struct StoreStart {
  std::unique_ptr<store::Store> store;
  std::optional<core::PersistedState> stored;
};

std::variant<StoreStart, store::StoreError> open_store(const std::string& path, const core::PlantConfig& cfg);

class AgentTruth {
 public:
  explicit AgentTruth(const core::PlantConfig& cfg) : cfg_(cfg) {}

  // Keeps the latest status of each agent; a malformed one is refused with the reason.
  std::optional<std::string> saw(const wire::AgentStatus& status);
  // The manager has the end of action `id` of `agent`. An agent writes its
  // report, then its status, on two topics: a status still showing that
  // action in flight was written before the report, so it is behind.
  void ended(core::AgentId agent, core::ActionId id);
  // What `agent`'s latest status says of its action in flight, as it comes
  // back after a silence; whether it started again since is told once.
  core::AgentReturn take_return(core::AgentId agent);
  // Agents whose latest status is behind their latest reports.
  std::set<core::AgentId> behind() const;
  // `base` with every agent's own part written over it, but those of `skip`.
  core::PlantState truth(const core::PlantState& base, const std::set<core::AgentId>& skip = {}) const;
  // Every agent of the plant has said where its discs are.
  bool complete() const { return latest_.size() == static_cast<std::size_t>(agent_count()); }
  // Complete, and no agent is still executing a command of the manager that
  // died (its end would change the truth after the restart read it).
  bool settled() const;
  std::size_t heard() const { return latest_.size(); }
  int agent_count() const { return cfg_.columns + 1 + cfg_.players() + 1; }

 private:
  core::PlantConfig cfg_;
  std::map<core::AgentId, wire::AgentStatus> latest_;
  std::map<core::AgentId, std::deque<core::ActionId>> ended_;  // the latest few per agent
  // A process's count of ended actions only grows: one that shrinks is a new process.
  std::map<core::AgentId, std::uint64_t> ends_counted_;
  std::set<core::AgentId> restarted_;
};

}  // namespace mhm::manager_dds
