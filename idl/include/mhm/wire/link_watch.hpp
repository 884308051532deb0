#pragma once
// When a process must join the domain again as a new participant because a
// link has become one-sided, which Fast DDS 2.9 never mends (FASTDDS-NOTES,
// "Leases and shutdown"). A participant's lease ran out at our end (we heard
// nothing from it for 10 s: a link lost one way or both) and later it is
// heard again, the same participant: if it did not drop us meanwhile (the
// link was lost one way only), it never sends us its endpoints again, nor
// matches ours, and each side waits for the other for good. A new
// participant of ours is discovered afresh by everyone, which mends it; if
// both sides had dropped each other, joining again costs a rediscovery.
// A participant that left cleanly, or came back as a new one (a restart),
// is no reason. No DDS here: Node feeds it discovery events.

#include <map>
#include <optional>
#include <string>

namespace mhm::wire {

class LinkWatch {
 public:
  // Its lease ran out at our end.
  void dropped(const std::string& guid_prefix, const std::string& name) { dropped_[guid_prefix] = name; }
  // It said goodbye: gone for good, whatever comes later with that prefix.
  void left(const std::string& guid_prefix) { dropped_.erase(guid_prefix); }
  void discovered(const std::string& guid_prefix) {
    const auto it = dropped_.find(guid_prefix);
    if (it == dropped_.end()) return;
    if (!reason_) {
      reason_ = "heard again " + (it->second.empty() ? guid_prefix : it->second) +
                ", whose participant lease had run out here (a link lost one way past the lease is never mended)";
    }
    dropped_.erase(it);
  }
  // The reason to join again, once; nullopt when there is none.
  std::optional<std::string> take_reason() {
    auto r = std::move(reason_);
    reason_.reset();
    return r;
  }
  // A new participant of ours: what the old one knew is void.
  void reset() {
    dropped_.clear();
    reason_.reset();
  }

 private:
  std::map<std::string, std::string> dropped_;  // guid prefix -> participant name
  std::optional<std::string> reason_;
};

}  // namespace mhm::wire
