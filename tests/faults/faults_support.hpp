#pragma once
// What the fault tests share: listeners who keep the plant loaded through
// faults (short calls, so a dead manager only stalls them briefly), the
// record of every status they saw.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "mhm/clients/manager_client.hpp"
#include "mhm/core/requests.hpp"
#include "eventually.hpp"
#include "logs.hpp"
#include "plant_fixture.hpp"

namespace mhm::testing {

using namespace std::chrono_literals;
using core::RejectReason;
using core::RequestState;

inline std::string test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name();
}

inline const std::string kStillPlaying = "still playing after a manager restart";

// Every status of every request the clients saw, in arrival order.
class StatusLog {
 public:
  void attach(clients::ManagerClient& c) {
    c.on_status([this](const wire::RequestStatus& s) {
      std::lock_guard lock(mutex_);
      seen_[s.id()].push_back(s);
    });
  }
  std::map<std::uint64_t, std::vector<wire::RequestStatus>> seen() {
    std::lock_guard lock(mutex_);
    return seen_;
  }

 private:
  std::mutex mutex_;
  std::map<std::uint64_t, std::vector<wire::RequestStatus>> seen_;
};

// Users at posts 0..n-1 who ask for random discs and stop after listening a while.
class Listeners {
 public:
  Listeners(Plant& plant, int users, unsigned seed) : plant_(plant), rng_(seed) {
    for (int u = 0; u < users; ++u) users_.push_back({"listener" + std::to_string(u), u, 0, {}});
  }

  // One round: each user acts once. Calls that get no answer are simply
  // tried again next round (the manager may be down).
  void act(bool new_requests, Clock::duration listen = 400ms) {
    for (User& u : users_) {
      const auto s = u.request ? plant_.client().status(u.request) : std::nullopt;
      const auto state = s ? static_cast<RequestState>(s->state()) : RequestState::Queued;
      if (u.request && s && core::is_final(state)) u.request = 0;
      if (u.request) {
        if (state == RequestState::Playing) {
          if (!u.playing_since) u.playing_since = Clock::now();
          if (Clock::now() - *u.playing_since > listen) call(u, clients::stop_request(u.name));
        }
        continue;
      }
      if (!new_requests || std::uniform_int_distribution<>(0, 3)(rng_) != 0) continue;
      const int disc = std::uniform_int_distribution<>(0, plant_.config().discs - 1)(rng_);
      call(u, clients::play_request(u.name, u.post, disc));
    }
  }
  // Stops whoever listens, until every accepted request has ended or the deadline passes.
  bool drain(Clock::duration within) {
    const auto deadline = Clock::now() + within;
    while (Clock::now() < deadline) {
      act(false, 0ms);
      if (all_ended()) return true;
      std::this_thread::sleep_for(50ms);
    }
    return all_ended();
  }
  bool all_ended() {
    for (const auto id : accepted_) {
      const auto s = plant_.client().status(id);
      if (!s || !core::is_final(static_cast<RequestState>(s->state()))) return false;
    }
    return true;
  }
  // The accepted requests not ended yet, with their last status, for a failure message.
  std::string open_requests() {
    std::string out;
    for (const auto id : accepted_) {
      const auto s = plant_.client().status(id);
      if (s && core::is_final(static_cast<RequestState>(s->state()))) continue;
      out += "request " + std::to_string(id) + ": " +
             (s ? core::to_string(static_cast<RequestState>(s->state())) + std::string(" ") + s->reason().to_string()
                : std::string("no status")) +
             "\n";
    }
    return out;
  }
  const std::vector<std::uint64_t>& accepted() const { return accepted_; }
  int no_answer() const { return no_answer_; }

 private:
  struct User {
    std::string name;
    int post;
    std::uint64_t request;
    std::optional<Clock::time_point> playing_since;
  };

  void call(User& u, const wire::UserRequest& r) {
    auto answer = plant_.client().call(r, 700ms);
    if (std::holds_alternative<clients::NoAnswer>(answer)) {
      ++no_answer_;
      return;
    }
    const auto& reply = std::get<wire::UserReply>(answer);
    const bool play = r.kind() == 0;
    if (play && reply.ok()) {
      u.request = reply.request_id();
      u.playing_since.reset();
      accepted_.push_back(reply.request_id());
    } else if (play && static_cast<RejectReason>(reply.code()) == RejectReason::UserListening) {
      // A play accepted just before a crash whose reply was lost: stop it.
      plant_.client().call(clients::stop_request(u.name), 700ms);
    }
  }

  Plant& plant_;
  std::mt19937 rng_;
  std::vector<User> users_;
  std::vector<std::uint64_t> accepted_;
  int no_answer_{0};
};

// Checks every accepted request ended with a reason, and none reached a
// player twice. Returns the number that ended done.
inline int expect_ended_properly(const std::vector<std::uint64_t>& accepted, clients::ManagerClient& client,
                                 StatusLog& log) {
  const auto seen = log.seen();
  int done = 0;
  for (const auto id : accepted) {
    const auto s = client.status(id);
    if (!s) {
      ADD_FAILURE() << "request " << id << " has no status";
      continue;
    }
    const auto state = static_cast<RequestState>(s->state());
    EXPECT_TRUE(state == RequestState::Done || state == RequestState::Failed || state == RequestState::Cancelled)
        << "request " << id << " ended " << core::to_string(state) << ": " << s->reason().to_string();
    EXPECT_FALSE(s->reason().to_string().empty()) << "request " << id;
    int served = 0;
    if (auto it = seen.find(id); it != seen.end()) {
      std::uint64_t last_playing_at = 0;
      for (const auto& st : it->second) {
        if (static_cast<RequestState>(st.state()) != RequestState::Playing || st.reason().to_string() == kStillPlaying)
          continue;
        // The same Playing sample may be delivered twice (transient-local on a rematch).
        if (static_cast<std::uint64_t>(st.playing_at_us()) != last_playing_at) ++served;
        last_playing_at = static_cast<std::uint64_t>(st.playing_at_us());
      }
    }
    EXPECT_LE(served, 1) << "request " << id << " was served " << served << " times";
    done += state == RequestState::Done;
  }
  return done;
}

}  // namespace mhm::testing
