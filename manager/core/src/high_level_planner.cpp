#include "mhm/core/high_level_planner.hpp"

#include <algorithm>
#include <limits>

namespace mhm::core {

const char* to_string(MacroKind k) {
  switch (k) {
    case MacroKind::Deliver:
      return "deliver";
    case MacroKind::Return:
      return "return";
    case MacroKind::Stow:
      return "stow";
  }
  return "?";
}

namespace {

class Fifo final : public Policy {
 public:
  std::string_view name() const override { return "fifo"; }
  double rank(const MacroAction& m, double, TimeUs) const override { return static_cast<double>(m.created); }
};

class ShortestFirst final : public Policy {
 public:
  std::string_view name() const override { return "spt"; }
  double rank(const MacroAction& m, double estimate_s, TimeUs) const override { return estimate_s * m.priority; }
};

// Divides the spt rank by (1 + wait / horizon): a request that has waited a
// horizon counts half as long, so overload cannot starve it for ever.
class ShortestFirstAging final : public Policy {
 public:
  std::string_view name() const override { return "spt_aging"; }
  double rank(const MacroAction& m, double estimate_s, TimeUs now) const override {
    const double waited = to_seconds(now - m.created);
    return estimate_s * m.priority / (1.0 + waited / kHorizonS);
  }

 private:
  static constexpr double kHorizonS = 120.0;
};

}  // namespace

const std::vector<std::string>& policy_names() {
  static const std::vector<std::string> names{"fifo", "spt", "spt_aging"};
  return names;
}

std::unique_ptr<Policy> make_policy(std::string_view name) {
  if (name == "fifo") return std::make_unique<Fifo>();
  if (name == "spt") return std::make_unique<ShortestFirst>();
  if (name == "spt_aging") return std::make_unique<ShortestFirstAging>();
  return nullptr;
}

HighLevelPlanner::HighLevelPlanner(int columns, std::unique_ptr<Policy> policy)
    : lists_(static_cast<std::size_t>(columns)), policy_(std::move(policy)) {}

void HighLevelPlanner::add(MacroAction m) { lists_[static_cast<std::size_t>(m.column)].push_back(m); }

MacroAction* HighLevelPlanner::find(MacroId id) {
  for (auto& list : lists_)
    for (auto& m : list)
      if (m.id == id) return &m;
  return nullptr;
}

bool HighLevelPlanner::remove(MacroId id) { return take(id).has_value(); }

std::optional<MacroAction> HighLevelPlanner::take(MacroId id) {
  for (auto& list : lists_) {
    auto it = std::find_if(list.begin(), list.end(), [&](const MacroAction& m) { return m.id == id; });
    if (it == list.end()) continue;
    MacroAction m = *it;
    // Order within a list carries no meaning (the policy decides), so the
    // cheapest erase will do.
    *it = list.back();
    list.pop_back();
    return m;
  }
  return std::nullopt;
}

std::size_t HighLevelPlanner::size() const {
  std::size_t n = 0;
  for (const auto& l : lists_) n += l.size();
  return n;
}

std::optional<MacroId> HighLevelPlanner::select(int column, const Estimator& estimate, TimeUs now) const {
  std::optional<MacroId> best;
  double best_rank = std::numeric_limits<double>::infinity();
  TimeUs best_created = kNever;
  for (const MacroAction& m : lists_[static_cast<std::size_t>(column)]) {
    const auto e = estimate(m);
    if (!e) continue;
    const double r = policy_->rank(m, *e, now);
    // Ties go to the older macro action, so equal work is served in order.
    if (r < best_rank || (r == best_rank && m.created < best_created)) {
      best = m.id;
      best_rank = r;
      best_created = m.created;
    }
  }
  return best;
}

}  // namespace mhm::core
