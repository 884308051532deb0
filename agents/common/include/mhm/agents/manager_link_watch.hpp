#pragma once
// The manager's half of a one-sided link, seen from an agent. Fast DDS 2.9
// never mends a link whose participant lease ran out at one end only
// (FASTDDS-NOTES "Leases and shutdown"): the end that dropped us rediscovers
// our participant, but the end that did not (we) keeps its old matches, and
// the other's acknowledgements count as repeats, so what we write never
// reaches it again. wire::LinkWatch covers the side that dropped a
// participant; this watch covers ours, when it was the manager that dropped
// us while we kept hearing it (a link lost one way, toward the manager):
//
//  - a participant that wrote us commands still reads our reports, but its
//    command writers have been unmatched for `bound`;
//  - the manager's plant snapshot lists us as lost (PlantSnapshot.lost: gone
//    for it) while, as we see it, our command reader and report writer both
//    match it, for `lost_bound`: it cannot hear us, although we hear it. Past
//    its participant lease it drops us for good, so we join again before it
//    does (a shorter loss mends by itself, and is no reason);
//  - we heard its snapshots, and none for `silence_bound` (longer than the
//    participant lease) while our links with it still look matched: it
//    dropped us and no longer writes to us at all. A manager killed is
//    unmatched at its lease before that, and a restarted one is a new
//    participant: neither is a reason.
//
// The agent then joins again as a new participant, which both ends discover
// afresh. The last two reasons wait twice as long after each join that did
// not bring us back in service (at most 8 times), so a link that stays
// one-sided cannot make a loop of joins.
// No DDS, no clock of its own: the agent feeds it its matches, the
// snapshots it hears and the time.

#include <algorithm>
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

  explicit ManagerLinkWatch(Clock::duration bound, Clock::duration lost_bound = std::chrono::seconds(6),
                            Clock::duration silence_bound = std::chrono::seconds(15))
      : bound_(bound), lost_bound_(lost_bound), silence_bound_(silence_bound) {}

  // A plant snapshot heard; `lists_us`: we are in its `lost`.
  void snapshot(bool lists_us, Clock::time_point now) {
    heard_snapshot_ = now;
    if (!lists_us) {
      lost_since_.reset();
      joins_ = 0;  // the manager hears us: the joins worked
    } else if (!lost_since_) {
      lost_since_ = now;
    }
  }

  // After the matches changed, and every turn; the reason to join again, once.
  std::optional<std::string> check(const wire::MatchedBy& matched, Clock::time_point now) {
    std::optional<std::string> why = unmatched_writers(matched, now);
    if (!linked(matched)) {
      linked_since_.reset();
    } else if (!linked_since_) {
      linked_since_ = now;
    }
    if (!why && linked_since_) why = one_way(now);
    if (why) reset();
    return why;
  }

  // A new participant of ours: what the old one matched and heard is void
  // (the joins made so far are kept).
  void reset() {
    managers_.clear();
    unmatched_since_.clear();
    linked_since_.reset();
    lost_since_.reset();
    heard_snapshot_.reset();
  }

 private:
  std::optional<std::string> unmatched_writers(const wire::MatchedBy& matched, Clock::time_point now) {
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
          << ms(now - since) << " ms";
        why = o.str();
      }
    }
    // Gone altogether (killed, or left): forget it.
    std::erase_if(unmatched_since_, [&](const auto& e) { return !matched.count(e.first); });
    std::erase_if(managers_, [&](const auto& p) { return !matched.count(p); });
    return why;
  }

  // A participant that writes us commands and reads our reports, as we see it.
  static bool linked(const wire::MatchedBy& matched) {
    return std::any_of(matched.begin(), matched.end(),
                       [](const auto& e) { return e.second.command_writers > 0 && e.second.report_readers > 0; });
  }

  std::optional<std::string> one_way(Clock::time_point now) {
    const auto wait = [this](Clock::duration base) { return base * (1 << std::min(joins_, 3)); };
    std::ostringstream o;
    if (lost_since_) {
      const auto since = std::max(*lost_since_, *linked_since_);
      if (now - since >= wait(lost_bound_)) {
        o << "the manager has listed us as lost for " << ms(now - since)
          << " ms while we hear it and our links with it look matched (a link lost one way)";
      }
    } else if (heard_snapshot_) {
      const auto since = std::max(*heard_snapshot_, *linked_since_);
      if (now - since >= wait(silence_bound_)) {
        o << "no plant snapshot from the manager for " << ms(now - since)
          << " ms while our links with it look matched (it dropped our participant)";
      }
    }
    if (o.str().empty()) return std::nullopt;
    ++joins_;
    return o.str();
  }

  static long long ms(Clock::duration d) { return std::chrono::duration_cast<std::chrono::milliseconds>(d).count(); }

  Clock::duration bound_;
  Clock::duration lost_bound_;
  Clock::duration silence_bound_;
  std::set<wire::Participant> managers_;  // participants whose command writers matched us
  std::map<wire::Participant, Clock::time_point> unmatched_since_;
  std::optional<Clock::time_point> linked_since_;    // a manager writes and reads us, as we see it
  std::optional<Clock::time_point> lost_since_;      // the snapshots have listed us as lost since
  std::optional<Clock::time_point> heard_snapshot_;  // the latest snapshot heard
  int joins_{0};                                     // joins for a one-way link since the manager last heard us
};

}  // namespace mhm::agents
