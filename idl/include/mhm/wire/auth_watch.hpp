#pragma once
// When a secured process must join the domain again because a peer it has
// discovered never authenticates (FASTDDS-NOTES, "Security with many
// participants"). Fast DDS 2.9 starts the PKI-DH handshake once per newly
// discovered participant and resends on a fixed schedule; in a start of many
// processes at once a pair may end with one side waiting for a message the
// other never sends again, and neither recovers: their endpoints never match,
// nothing is logged. A new participant of ours is discovered afresh and
// authenticates from the start. A peer that fails authentication (no
// certificate of our CA, another plant's) is refused, never a reason: an
// intruder must not make the plant join again. No DDS here: Node feeds it
// the discovery and authentication events.

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace mhm::wire {

class AuthWatch {
 public:
  using Clock = std::chrono::steady_clock;
  explicit AuthWatch(Clock::duration bound) : bound_(bound) {}

  void discovered(const std::string& guid_prefix, const std::string& name, Clock::time_point now) {
    if (authorized_.count(guid_prefix) || refused_.count(guid_prefix)) return;
    pending_.try_emplace(guid_prefix, Pending{name, now});
  }
  void authorized(const std::string& guid_prefix) {
    pending_.erase(guid_prefix);
    authorized_.insert(guid_prefix);
  }
  void refused(const std::string& guid_prefix) {
    pending_.erase(guid_prefix);
    refused_.insert(guid_prefix);
  }
  // Dropped by its lease or gone: a later discovery starts anew.
  void gone(const std::string& guid_prefix) {
    pending_.erase(guid_prefix);
    authorized_.erase(guid_prefix);
  }
  // The reason to join again when a peer has waited past the bound, once;
  // nullopt when none has.
  std::optional<std::string> overdue(Clock::time_point now) {
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      if (now - it->second.since < bound_) continue;
      const auto s = std::chrono::duration_cast<std::chrono::seconds>(now - it->second.since).count();
      std::string why = "participant " + (it->second.name.empty() ? it->first : it->second.name) + " discovered " +
                        std::to_string(s) + " s ago never authenticated (a PKI-DH handshake lost for good)";
      pending_.erase(it);
      return why;
    }
    return std::nullopt;
  }
  std::size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    std::string name;
    Clock::time_point since;
  };
  Clock::duration bound_;
  std::map<std::string, Pending> pending_;  // guid prefix -> discovered, not yet authenticated
  std::set<std::string> authorized_;
  std::set<std::string> refused_;
};

}  // namespace mhm::wire
