#include "mhm/store/store_outputs.hpp"

namespace mhm::store {

void StoreOutputs::send(const core::Action& command) {
  if (holding_)
    held_.emplace_back(command);
  else
    inner_.send(command);
}

void StoreOutputs::publish(const core::RequestStatus& status) {
  // A rejected play never became a request: there is nothing to keep.
  if (status.id != 0 && status.state != core::RequestState::Rejected) store_.request_changed(status);
  if (holding_)
    held_.emplace_back(status);
  else
    inner_.publish(status);
}

void StoreOutputs::user_changed(const core::UserRecord& record) {
  store_.user_changed(record);
  inner_.user_changed(record);
}

void StoreOutputs::begin() {
  store_.begin();
  holding_ = true;
}

std::optional<StoreError> StoreOutputs::end(const core::Manager& manager, core::TimeUs now) {
  auto error = store_.commit(manager.persisted(now));
  if (error) last_error_ = error;
  release();
  return error;
}

void StoreOutputs::release() {
  holding_ = false;
  // Moved out first: delivering may lead the inner outputs to call back
  // into a new transaction (a test harness does).
  auto held = std::move(held_);
  held_.clear();
  // Commands first: a device waits for its command, a listener's screen
  // does not wait for "executing" (each write costs a DDS send).
  for (const auto& h : held) {
    if (const auto* a = std::get_if<core::Action>(&h)) inner_.send(*a);
  }
  for (const auto& h : held) {
    if (const auto* s = std::get_if<core::RequestStatus>(&h)) inner_.publish(*s);
  }
}

}  // namespace mhm::store
