#pragma once
// The hint book: browsing hints (the paper's future work: a user looking at
// a disc's page before pressing play) and the speculative fetches they
// cause. It admits hints like requests (a disqualified user, an unknown disc
// or post, a flood: refused with the reason), keeps the live ones (one per
// user: a person looks at one page at a time; at most one per post in all,
// the oldest dropped beyond that), and keeps the account of the discs
// fetched ahead: which task carries each, which request took it over, which
// went home unused. It decides nothing about the plant: the manager asks it
// which discs are wanted and tells it what it did.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/procedural_net.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

struct Hint {
  UserId user;
  PostId post{-1};
  DiscId disc{kNoDisc};
  TimeUs time{0};  // when the user opened the page, as the sender saw it (for logs)
};

// A disc fetched ahead of its request: in flight while its task is in the
// plan, then parked in `player` (on the tray or loaded) until a request takes
// it over or it goes home.
struct Prefetch {
  DiscId disc{kNoDisc};
  TaskId task{0};
  int player{-1};
  TimeUs since{0};
};

struct HintCounts {
  std::uint64_t hints{0};  // accepted
  std::uint64_t refused{0};
  std::uint64_t hint_hits{0};           // requests for a disc a live hint named
  std::uint64_t prefetches{0};          // discs fetched ahead
  std::uint64_t prefetch_hits{0};       // taken over by a request
  std::uint64_t prefetches_wasted{0};   // sent home unused
  std::uint64_t prefetches_yielded{0};  // called off before the disc left its shelf
};

class HintBook {
 public:
  HintBook(const HintsSpec& spec, int discs, int posts);

  // A hint at `now`, refused with the reason or kept as the live hint of its
  // post and user. `user_disqualified` comes from the user registry.
  std::optional<Rejection> admit(const Hint& h, bool user_disqualified, TimeUs now);

  // Live hints (not past the horizon), newest first, whose disc is not
  // already fetched ahead.
  std::vector<Hint> wanted(TimeUs now) const;
  // Some live hint names the disc.
  bool hinted(DiscId d, TimeUs now) const;

  void fetching(const Prefetch& p);
  const Prefetch* prefetch(DiscId d) const;
  bool holds(DiscId d) const { return prefetches_.count(d) != 0; }
  std::vector<Prefetch> prefetches() const;
  // The discs fetched ahead that no live hint names any more: a wrong
  // hint's disc, to go home in idle time.
  std::vector<Prefetch> unwanted(TimeUs now) const;
  // When the next hint of a disc fetched ahead runs out (its disc is then
  // unwanted); kNever when none.
  TimeUs next_expiry() const;

  // A request for `d` arrives: a live hint for it is a hit and is used up;
  // its prefetch, if any, is handed to the request.
  std::optional<Prefetch> on_request(DiscId d, TimeUs now);
  // The disc goes home unused, or its fetch was called off before the disc
  // moved (a real request needed the gripper, a fault): it leaves the book.
  void sent_home(DiscId d);
  void called_off(DiscId d, bool disc_moved);

  const HintCounts& counts() const { return counts_; }
  std::size_t live() const { return live_.size(); }

 private:
  struct Live {
    Hint hint;
    TimeUs at{0};  // received
  };
  bool expired(const Live& l, TimeUs now) const;
  void drop_oldest();
  void forget_quiet_users(TimeUs now);

  HintsSpec spec_;
  int discs_;
  int posts_;
  std::unordered_map<UserId, Live> live_;
  std::unordered_map<UserId, std::deque<TimeUs>> recent_;  // receipt times in the last minute
  std::size_t recent_pruned_at_{64};
  std::map<DiscId, Prefetch> prefetches_;
  HintCounts counts_;
};

}  // namespace mhm::core
