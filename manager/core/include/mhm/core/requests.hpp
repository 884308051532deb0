#pragma once
// Requests and their life (DESIGN.md section 4).

#include <string>
#include <variant>

#include "mhm/core/types.hpp"

namespace mhm::core {

enum class RequestState : std::uint8_t {
  Queued,     // accepted, waiting for the planner
  Assigned,   // player and shelf chosen, macro action pending
  Executing,  // its actions are in the procedural net
  Playing,    // the listener hears the disc
  Done,       // stopped and ended normally
  Rejected,
  Cancelled,
  Abandoned,  // the user gave up while waiting
  Failed,     // a fault made it impossible
};
const char* to_string(RequestState s);
bool is_final(RequestState s);

enum class RejectReason : std::uint8_t {
  UnknownDisc,
  DiscBusy,         // already playing or in transit for someone else
  DiscUnavailable,  // its whereabouts are uncertain, or its column is out of service
  UnknownPost,
  PostBusy,
  UserListening,  // a second play from a user who already has one
  UserDisqualified,
  TooManyRequests,
  UnknownRequest,
  NotCancellable,
  NothingToStop,
  BadPriority,
  Overloaded,  // the manager sheds load
  Malformed,
  NotPermitted,  // the request's role may not ask for its kind (a kiosk taking an agent out of service)
};
const char* to_string(RejectReason r);

struct Rejection {
  RejectReason code{RejectReason::Malformed};
  std::string reason;  // for the user, e.g. "disc 812 is unknown (the library has 480)"
};

struct PlayRequest {
  UserId user;
  PostId post{-1};
  DiscId disc{kNoDisc};
};

struct RequestStatus {
  RequestId id{0};
  UserId user;
  PostId post{-1};
  DiscId disc{kNoDisc};
  RequestState state{RequestState::Queued};
  std::string reason;  // why it ended, or what it waits for
  int player{-1};      // chosen player, -1 before assignment
  TimeUs accepted_at{0};
  TimeUs playing_at{-1};  // -1 until it plays; waiting = playing_at - accepted_at
  TimeUs changed_at{0};
};

template <class T>
using Result = std::variant<T, Rejection>;

}  // namespace mhm::core
