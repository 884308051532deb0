#pragma once
// The reconciler: the manager's current state made to agree with the
// agents' truth (their transient-local statuses), wholesale at a restart, or
// disc by disc in an audit (like a tape library's), which lists every
// difference and, with repair, adopts the agents' truth. The requests that
// depend on the discs are the manager's to carry on or plan again.

#include <set>

#include "mhm/core/fault_policy.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/core/plan.hpp"

namespace mhm::core {

class Reconciler {
 public:
  Reconciler(PlantState& current, Plan& plan, FaultPolicy& faults, ManagerOutputs& out);

  // A restart: no action is in flight, the truth is adopted as it is; a disc
  // no agent has is uncertain.
  void adopt(const PlantState& truth, TimeUs now);
  // Compares each disc not in motion; with repair, adopts the agents' record
  // of it (its doubt cleared or kept) and computes the prediction again.
  AuditReport audit(const PlantState& truth, bool repair, TimeUs now);

 private:
  std::set<DiscId> discs_in_flight() const;
  PlantState& current_;
  Plan& plan_;
  FaultPolicy& faults_;
  ManagerOutputs& out_;
};

}  // namespace mhm::core
