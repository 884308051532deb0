#pragma once
// The manager's half of a one-sided link, seen from an agent: the manager
// dropped our participant (it heard nothing from us for the participant
// lease: a link lost one way) and heard us again, and now reads our reports
// and statuses but its command writers never match our reader again (Fast
// DDS 2.9, FASTDDS-NOTES "Leases and shutdown"). At our end: a participant
// that wrote us commands still reads our reports, but its command writers
// have been unmatched for `bound`. A manager killed loses all its endpoints
// at once, and a restarted one is a new participant: neither is a reason.
// The agent then joins again as a new participant, which both ends discover
// afresh (wire::LinkWatch covers the side that dropped a participant).
// No DDS, no clock of its own: the agent feeds it its matches and times.

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "mhm/wire/agent_status.hpp"

namespace mhm::agents {

class ManagerLinkWatch {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ManagerLinkWatch(Clock::duration bound) : bound_(bound) {}

  // After the matches changed, and every turn; the reason to join again, once.
  std::optional<std::string> check(const wire::MatchedBy& matched, Clock::time_point now) {
    std::optional<std::string> why;
    for (const auto& [participant, m] : matched) {
      if (m.command_writers > 0) {
        managers_.insert(participant);
        unmatched_since_.erase(participant);
        continue;
      }
      if (!managers_.count(participant) || m.report_readers == 0) continue;
      const auto since = unmatched_since_.emplace(participant, now).first->second;
      if (!why && now - since >= bound_) {
        std::ostringstream o;
        o << "the manager " << participant << " reads our reports but its command writers have not matched us for "
          << std::chrono::duration_cast<std::chrono::milliseconds>(now - since).count() << " ms";
        why = o.str();
      }
    }
    // Gone altogether (killed, or left): forget it.
    std::erase_if(unmatched_since_, [&](const auto& e) { return !matched.count(e.first); });
    std::erase_if(managers_, [&](const auto& p) { return !matched.count(p); });
    if (why) reset();
    return why;
  }

  // A new participant of ours: what the old one matched is void.
  void reset() {
    managers_.clear();
    unmatched_since_.clear();
  }

 private:
  Clock::duration bound_;
  std::set<wire::Participant> managers_;  // participants whose command writers matched us
  std::map<wire::Participant, Clock::time_point> unmatched_since_;
};

}  // namespace mhm::agents
