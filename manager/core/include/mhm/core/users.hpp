#pragma once
// Users as the manager sees them: a priority factor each, and the paper's
// "disqualifying" of over-requesting users. A user who has too many requests
// active at once, or makes too many within a sliding window, is refused for a
// while, and every refusal says which limit, the numbers, and until when.

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

struct UserAdmission {
  bool ok;
  Rejection rejection;
};

// What the store keeps of one user to survive a manager restart.
struct UserRecord {
  UserId user;
  int active{0};
  std::optional<double> priority;    // set by an operator; default_priority when empty
  TimeUs disqualified_until{0};      // 0 when not disqualified
  std::string disqualified_because;  // the limit that was crossed
  std::vector<TimeUs> attempts;      // play attempts still inside the window
};

class UserRegistry {
 public:
  // Throws std::invalid_argument for a non-positive window or negative limits.
  explicit UserRegistry(const UsersSpec& spec);

  // Called for every play attempt: enforces disqualification, max_active_requests and
  // max_requests_per_window (sliding window of window_s). Crossing a limit disqualifies the user
  // for disqualify_s and answers TooManyRequests naming the limit; later attempts while the
  // disqualification lasts answer UserDisqualified with the time left and the original cause.
  std::optional<Rejection> admit(const UserId& u, TimeUs now);
  void on_accepted(const UserId& u, TimeUs now);  // counts an active request
  void on_ended(const UserId& u);                 // an active request ended (any final state)
  int active(const UserId& u) const;
  double priority(const UserId& u) const;                       // default_priority when never set
  Result<double> set_priority(const UserId& u, double factor);  // refuses <= 0, NaN, > 100
  bool disqualified(const UserId& u, TimeUs now) const;
  TimeUs disqualified_until(const UserId& u) const;  // 0 when not
  // Users known. Bounded: users with nothing active, no disqualification, no operator-set
  // priority and no attempt left in the window are forgotten (amortised, during admit).
  std::size_t size() const { return users_.size(); }

  // For the store.
  std::vector<UserRecord> records() const;
  std::optional<UserRecord> record(const UserId& u) const;  // nullopt: not (or no longer) known
  void restore(const std::vector<UserRecord>& records);

 private:
  struct User {
    int active{0};
    std::optional<double> priority;
    TimeUs disqualified_until{0};
    std::string disqualified_because;
    // Oldest first; at most max_requests_per_window + 1 long (cleared on disqualification),
    // so a small vector beats a deque (which allocates a 512-byte block per user).
    std::vector<TimeUs> attempts;
  };

  const User* find(const UserId& u) const;
  void expire(User& user, TimeUs now) const;
  bool forgettable(const User& user, TimeUs now) const;
  Rejection disqualify(User& user, const UserId& u, TimeUs now, std::string because);
  void sweep_if_due(TimeUs now);

  UsersSpec spec_;
  TimeUs window_;
  TimeUs disqualify_for_;
  std::unordered_map<UserId, User> users_;
  std::size_t sweep_at_size_;
};

}  // namespace mhm::core
