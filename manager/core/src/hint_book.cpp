#include "mhm/core/hint_book.hpp"

#include <algorithm>

namespace mhm::core {

namespace {
constexpr TimeUs kFloodWindow = 60 * kUsPerSecond;
}  // namespace

HintBook::HintBook(const HintsSpec& spec, int discs, int posts) : spec_(spec), discs_(discs), posts_(posts) {}

bool HintBook::expired(const Live& l, TimeUs now) const { return now - l.at > from_seconds(spec_.horizon_s); }

void HintBook::drop_oldest() {
  auto oldest = live_.begin();
  for (auto it = live_.begin(); it != live_.end(); ++it)
    if (it->second.at < oldest->second.at) oldest = it;
  if (oldest != live_.end()) live_.erase(oldest);
}

// The flood window of users who sent nothing for a minute is empty: they are
// forgotten, so the book stays the size of the users browsing now.
void HintBook::forget_quiet_users(TimeUs now) {
  if (recent_.size() < recent_pruned_at_) return;
  for (auto it = recent_.begin(); it != recent_.end();) {
    if (it->second.empty() || now - it->second.back() >= kFloodWindow)
      it = recent_.erase(it);
    else
      ++it;
  }
  recent_pruned_at_ = std::max<std::size_t>(64, 2 * recent_.size());
}

std::optional<Rejection> HintBook::admit(const Hint& h, bool user_disqualified, TimeUs now) {
  const auto refuse = [&](RejectReason code, std::string why) {
    ++counts_.refused;
    return std::optional<Rejection>(Rejection{code, "hint refused: " + std::move(why)});
  };
  if (h.user.empty() || h.user.size() > 64)
    return refuse(RejectReason::Malformed, "the user name must be 1 to 64 characters");
  if (user_disqualified)
    return refuse(RejectReason::UserDisqualified, "user " + h.user + " is disqualified for over-requesting");
  if (h.disc < 0 || h.disc >= discs_)
    return refuse(
        RejectReason::UnknownDisc,
        "disc " + std::to_string(h.disc) + " is unknown (the library has discs 0.." + std::to_string(discs_ - 1) + ")");
  if (h.post < 0 || h.post >= posts_)
    return refuse(RejectReason::UnknownPost,
                  "post " + std::to_string(h.post) + " is unknown (posts 0.." + std::to_string(posts_ - 1) + ")");
  forget_quiet_users(now);
  auto& times = recent_[h.user];
  while (!times.empty() && now - times.front() >= kFloodWindow) times.pop_front();
  if (static_cast<int>(times.size()) >= spec_.max_per_user_per_min)
    return refuse(RejectReason::TooManyRequests, "user " + h.user + " sent " + std::to_string(times.size()) +
                                                     " hints in the last minute (at most " +
                                                     std::to_string(spec_.max_per_user_per_min) + ")");
  times.push_back(now);
  // One page at a time: the user's earlier hint is superseded. More people
  // browsing than there are posts is a flood of names: the oldest goes.
  live_[h.user] = Live{h, now};
  if (static_cast<int>(live_.size()) > posts_) drop_oldest();
  ++counts_.hints;
  return std::nullopt;
}

std::vector<Hint> HintBook::wanted(TimeUs now) const {
  std::vector<const Live*> live;
  for (const auto& [user, l] : live_)
    if (!expired(l, now) && !holds(l.hint.disc)) live.push_back(&l);
  // Newest first; ties by user name, so the order never depends on hashing.
  std::sort(live.begin(), live.end(),
            [](const Live* a, const Live* b) { return a->at != b->at ? a->at > b->at : a->hint.user < b->hint.user; });
  std::vector<Hint> out;
  for (const Live* l : live) out.push_back(l->hint);
  return out;
}

bool HintBook::hinted(DiscId d, TimeUs now) const {
  return std::any_of(live_.begin(), live_.end(),
                     [&](const auto& kv) { return kv.second.hint.disc == d && !expired(kv.second, now); });
}

void HintBook::fetching(const Prefetch& p) {
  prefetches_[p.disc] = p;
  ++counts_.prefetches;
}

const Prefetch* HintBook::prefetch(DiscId d) const {
  auto it = prefetches_.find(d);
  return it == prefetches_.end() ? nullptr : &it->second;
}

std::vector<Prefetch> HintBook::prefetches() const {
  std::vector<Prefetch> out;
  for (const auto& [d, p] : prefetches_) out.push_back(p);
  return out;
}

std::vector<Prefetch> HintBook::unwanted(TimeUs now) const {
  std::vector<Prefetch> out;
  for (const auto& [d, p] : prefetches_)
    if (!hinted(d, now)) out.push_back(p);
  return out;
}

TimeUs HintBook::next_expiry() const {
  TimeUs due = kNever;
  for (const auto& [user, l] : live_)
    if (holds(l.hint.disc)) due = std::min(due, l.at + from_seconds(spec_.horizon_s) + 1);
  return due;
}

std::optional<Prefetch> HintBook::on_request(DiscId d, TimeUs now) {
  // The hint used up is the oldest live one for the disc (the name order
  // breaks ties): a run is the same on every library.
  auto used = live_.end();
  for (auto it = live_.begin(); it != live_.end(); ++it) {
    if (it->second.hint.disc != d || expired(it->second, now)) continue;
    if (used == live_.end() || it->second.at < used->second.at ||
        (it->second.at == used->second.at && it->first < used->first))
      used = it;
  }
  if (used != live_.end()) {
    ++counts_.hint_hits;
    live_.erase(used);
  }
  auto it = prefetches_.find(d);
  if (it == prefetches_.end()) return std::nullopt;
  Prefetch p = it->second;
  prefetches_.erase(it);
  ++counts_.prefetch_hits;
  return p;
}

void HintBook::sent_home(DiscId d) {
  if (prefetches_.erase(d) != 0) ++counts_.prefetches_wasted;
}

void HintBook::called_off(DiscId d, bool disc_moved) {
  if (prefetches_.erase(d) == 0) return;
  if (disc_moved)
    ++counts_.prefetches_wasted;
  else
    ++counts_.prefetches_yielded;
}

}  // namespace mhm::core
