#include "mhm/core/users.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace mhm::core {

namespace {

constexpr double kMaxPriority = 100.0;
// Forgetting idle users runs when the table doubles since the last sweep, so
// its cost is amortised O(1) per admit and the table stays within twice the
// users that still matter (plus this floor).
constexpr std::size_t kMinSweepSize = 1024;

std::string seconds_text(TimeUs t) {
  char buf[48];
  const double s = to_seconds(t);
  if (std::abs(s - std::round(s)) < 0.05)
    std::snprintf(buf, sizeof buf, "%.0f", s);
  else
    std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}

std::string over_limit(int count, const std::string& what, int limit) {
  return std::to_string(count) + " " + what + ", limit " + std::to_string(limit);
}

}  // namespace

UserRegistry::UserRegistry(const UsersSpec& spec)
    : spec_(spec),
      window_(from_seconds(spec.window_s)),
      disqualify_for_(from_seconds(spec.disqualify_s)),
      sweep_at_size_(kMinSweepSize) {
  if (window_ <= 0) throw std::invalid_argument("UserRegistry: window_s must be > 0");
  if (disqualify_for_ < 0) throw std::invalid_argument("UserRegistry: disqualify_s must be >= 0");
  if (spec.max_active_requests < 0 || spec.max_requests_per_window < 0)
    throw std::invalid_argument("UserRegistry: negative request limit");
}

const UserRegistry::User* UserRegistry::find(const UserId& u) const {
  const auto it = users_.find(u);
  return it == users_.end() ? nullptr : &it->second;
}

// Attempts at t count while now - t < window.
void UserRegistry::expire(User& user, TimeUs now) const {
  const auto first_in =
      std::find_if(user.attempts.begin(), user.attempts.end(), [&](TimeUs t) { return now - t < window_; });
  user.attempts.erase(user.attempts.begin(), first_in);
  if (user.disqualified_until != 0 && user.disqualified_until <= now) {
    user.disqualified_until = 0;
    user.disqualified_because.clear();
  }
}

bool UserRegistry::forgettable(const User& user, TimeUs now) const {
  const bool window_expired = user.attempts.empty() || now - user.attempts.back() >= window_;
  return user.active == 0 && !user.priority && user.disqualified_until <= now && window_expired;
}

Rejection UserRegistry::disqualify(User& user, const UserId& u, TimeUs now, std::string because) {
  user.disqualified_until = now + disqualify_for_;
  user.disqualified_because = std::move(because);
  // A fresh start when the disqualification ends, not an instant relapse on old attempts.
  user.attempts.clear();
  return {RejectReason::TooManyRequests,
          "user " + u + " is disqualified for " + seconds_text(disqualify_for_) + " s: " + user.disqualified_because};
}

std::optional<Rejection> UserRegistry::admit(const UserId& u, TimeUs now) {
  sweep_if_due(now);
  User& user = users_[u];
  expire(user, now);
  if (user.disqualified_until > now)
    return Rejection{RejectReason::UserDisqualified, "user " + u + " is disqualified for another " +
                                                         seconds_text(user.disqualified_until - now) +
                                                         " s: " + user.disqualified_because};
  user.attempts.push_back(now);
  const int in_window = static_cast<int>(user.attempts.size());
  if (in_window > spec_.max_requests_per_window)
    return disqualify(
        user, u, now,
        over_limit(in_window, "requests in " + seconds_text(window_) + " s", spec_.max_requests_per_window));
  if (user.active >= spec_.max_active_requests)
    return disqualify(user, u, now, over_limit(user.active + 1, "active requests asked", spec_.max_active_requests));
  return std::nullopt;
}

void UserRegistry::sweep_if_due(TimeUs now) {
  if (users_.size() < sweep_at_size_) return;
  for (auto it = users_.begin(); it != users_.end();) {
    expire(it->second, now);
    it = forgettable(it->second, now) ? users_.erase(it) : std::next(it);
  }
  sweep_at_size_ = std::max(kMinSweepSize, 2 * users_.size());
}

void UserRegistry::on_accepted(const UserId& u, TimeUs /*now*/) { ++users_[u].active; }

void UserRegistry::on_ended(const UserId& u) {
  const auto it = users_.find(u);
  if (it != users_.end() && it->second.active > 0) --it->second.active;
}

int UserRegistry::active(const UserId& u) const {
  const User* user = find(u);
  return user == nullptr ? 0 : user->active;
}

double UserRegistry::priority(const UserId& u) const {
  const User* user = find(u);
  return user != nullptr && user->priority ? *user->priority : spec_.default_priority;
}

Result<double> UserRegistry::set_priority(const UserId& u, double factor) {
  if (!(factor > 0.0) || !(factor <= kMaxPriority)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", factor);
    return Rejection{RejectReason::BadPriority,
                     "priority factor for user " + u + " must be > 0 and <= 100, got " + buf};
  }
  users_[u].priority = factor;
  return factor;
}

bool UserRegistry::disqualified(const UserId& u, TimeUs now) const {
  const User* user = find(u);
  return user != nullptr && user->disqualified_until > now;
}

TimeUs UserRegistry::disqualified_until(const UserId& u) const {
  const User* user = find(u);
  return user == nullptr ? 0 : user->disqualified_until;
}

std::optional<UserRecord> UserRegistry::record(const UserId& u) const {
  const User* user = find(u);
  if (user == nullptr) return std::nullopt;
  return UserRecord{
      u, user->active, user->priority, user->disqualified_until, user->disqualified_because, user->attempts};
}

std::vector<UserRecord> UserRegistry::records() const {
  std::vector<UserRecord> out;
  out.reserve(users_.size());
  for (const auto& [id, user] : users_)
    out.push_back({id, user.active, user.priority, user.disqualified_until, user.disqualified_because, user.attempts});
  std::sort(out.begin(), out.end(), [](const UserRecord& a, const UserRecord& b) { return a.user < b.user; });
  return out;
}

void UserRegistry::restore(const std::vector<UserRecord>& records) {
  users_.clear();
  for (const UserRecord& r : records) {
    User& user = users_[r.user];
    user.active = std::max(0, r.active);
    user.priority = r.priority;
    user.disqualified_until = r.disqualified_until;
    user.disqualified_because = r.disqualified_because;
    user.attempts = r.attempts;
    std::sort(user.attempts.begin(), user.attempts.end());
  }
  sweep_at_size_ = std::max(kMinSweepSize, 2 * users_.size());
}

}  // namespace mhm::core
