#include "mhm/core/requests.hpp"

namespace mhm::core {

const char* to_string(RequestState s) {
  switch (s) {
    case RequestState::Queued:
      return "queued";
    case RequestState::Assigned:
      return "assigned";
    case RequestState::Executing:
      return "executing";
    case RequestState::Playing:
      return "playing";
    case RequestState::Done:
      return "done";
    case RequestState::Rejected:
      return "rejected";
    case RequestState::Cancelled:
      return "cancelled";
    case RequestState::Abandoned:
      return "abandoned";
    case RequestState::Failed:
      return "failed";
  }
  return "unknown";
}

bool is_final(RequestState s) {
  switch (s) {
    case RequestState::Queued:
    case RequestState::Assigned:
    case RequestState::Executing:
    case RequestState::Playing:
      return false;
    case RequestState::Done:
    case RequestState::Rejected:
    case RequestState::Cancelled:
    case RequestState::Abandoned:
    case RequestState::Failed:
      return true;
  }
  return true;
}

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::UnknownDisc:
      return "unknown_disc";
    case RejectReason::DiscBusy:
      return "disc_busy";
    case RejectReason::DiscUnavailable:
      return "disc_unavailable";
    case RejectReason::UnknownPost:
      return "unknown_post";
    case RejectReason::PostBusy:
      return "post_busy";
    case RejectReason::UserListening:
      return "user_listening";
    case RejectReason::UserDisqualified:
      return "user_disqualified";
    case RejectReason::TooManyRequests:
      return "too_many_requests";
    case RejectReason::UnknownRequest:
      return "unknown_request";
    case RejectReason::NotCancellable:
      return "not_cancellable";
    case RejectReason::NothingToStop:
      return "nothing_to_stop";
    case RejectReason::BadPriority:
      return "bad_priority";
    case RejectReason::Overloaded:
      return "overloaded";
    case RejectReason::Malformed:
      return "malformed";
    case RejectReason::NotPermitted:
      return "not_permitted";
  }
  return "unknown";
}

}  // namespace mhm::core
