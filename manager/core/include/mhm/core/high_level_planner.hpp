#pragma once
// The high-level planner: one list of pending macro actions per linear
// element (a server, hypotheses (i)-(iii) of the paper). The carousel and the
// interactions between agents are abstracted away here; the low-level planner
// deals with them. Only the least macro action of a list is ever committed to
// the net, so there is no plan to throw away when a request arrives
// (interleaving planning and execution, Georgeff & Lansky 1990).

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mhm/core/types.hpp"

namespace mhm::core {

using MacroId = std::uint64_t;

enum class MacroKind : std::uint8_t {
  Deliver,  // a listener's disc: shelf -> player (through the carousel if need be)
  Return,   // a stopped disc: player -> shelf
  Stow,     // a disc left in a gripper by a fault: gripper -> shelf
};
const char* to_string(MacroKind k);

struct MacroAction {
  MacroId id{0};
  MacroKind kind{MacroKind::Deliver};
  int column{0};         // the linear element whose list holds it
  RequestId request{0};  // Deliver: the request served
  DiscId disc{kNoDisc};
  int player{-1};        // Return: the player to empty
  double priority{1.0};  // the user's priority factor (lower is sooner)
  TimeUs created{0};
};

// How a policy orders a list: the macro action of least rank is committed.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string_view name() const = 0;
  // estimate_s: the macro action's estimated execution time from the
  // predicted gripper position.
  virtual double rank(const MacroAction& m, double estimate_s, TimeUs now) const = 0;
};

// "fifo": oldest first. "spt": shortest (estimate x priority) first, the
// paper's greedy, optimal for sum of waits under (i)-(iii) (Brassard &
// Bratley 1988). "spt_aging": spt whose rank falls with waiting time, so no
// request starves under overload.
std::unique_ptr<Policy> make_policy(std::string_view name);
const std::vector<std::string>& policy_names();

class HighLevelPlanner {
 public:
  HighLevelPlanner(int columns, std::unique_ptr<Policy> policy);

  // An id no macro action has had, for the next one made.
  MacroId new_id() { return next_id_++; }
  void add(MacroAction m);  // appends to its column's list
  bool remove(MacroId id);  // cancelled, abandoned, failed
  MacroAction* find(MacroId id);
  const std::vector<MacroAction>& pending(int column) const { return lists_[static_cast<std::size_t>(column)]; }
  // A macro action of this kind waits in the column's list.
  bool has_pending(int column, MacroKind kind) const {
    const auto& list = pending(column);
    return std::any_of(list.begin(), list.end(), [kind](const MacroAction& m) { return m.kind == kind; });
  }
  std::size_t size() const;
  const Policy& policy() const { return *policy_; }

  // The estimate of a macro action when it can be executed now, nullopt when
  // its execution conditions are not met (no free player, disc in transit...).
  using Estimator = std::function<std::optional<double>(const MacroAction&)>;
  // The executable macro action of least rank in a column's list. A single
  // pass, no sort: the greedy needs only the least element.
  std::optional<MacroId> select(int column, const Estimator& estimate, TimeUs now) const;
  // Takes a macro action out of its list (it is being committed).
  std::optional<MacroAction> take(MacroId id);

 private:
  std::vector<std::vector<MacroAction>> lists_;
  std::unique_ptr<Policy> policy_;
  MacroId next_id_{1};
};

}  // namespace mhm::core
