#pragma once
// The seam between the Manager and the store: a ManagerOutputs that forwards
// everything to the real outputs (the DDS adapter, a test) and hands the
// store what it must keep.
//
// One Manager call is one store transaction: begin(), the call, end(). While
// a transaction is open, commands and request statuses are held back and
// released only after the commit, so nothing the world acts on (an agent's
// command, a user's "accepted") can be lost by a crash between the two:
// write-ahead, at the granularity of a Manager call.

#include <optional>
#include <variant>
#include <vector>

#include "mhm/core/manager.hpp"
#include "mhm/store/store.hpp"

namespace mhm::store {

class StoreOutputs : public core::ManagerOutputs {
 public:
  StoreOutputs(core::ManagerOutputs& inner, Store& store) : inner_(inner), store_(store) {}

  void send(const core::Action& command) override;
  void publish(const core::RequestStatus& status) override;
  void note(core::TimeUs now, const std::string& text) override { inner_.note(now, text); }
  void disc_moved(core::DiscId disc, const core::Place& now_at) override { inner_.disc_moved(disc, now_at); }
  void user_changed(const core::UserRecord& record) override;

  void begin();
  // Commits what `manager` holds at `now`, then releases what was held back.
  // A store failure is returned; the outputs are released all the same (the
  // manager keeps serving from memory).
  std::optional<StoreError> end(const core::Manager& manager, core::TimeUs now);

  // begin(), call(), end(): one Manager call as one transaction.
  template <class Call>
  std::optional<StoreError> transact(const core::Manager& manager, core::TimeUs now, Call&& call) {
    begin();
    call();
    return end(manager, now);
  }

  Store& store() { return store_; }
  std::optional<StoreError> last_error() const { return last_error_; }

 private:
  void release();

  core::ManagerOutputs& inner_;
  Store& store_;
  bool holding_{false};
  std::vector<std::variant<core::Action, core::RequestStatus>> held_;
  std::optional<StoreError> last_error_;
};

}  // namespace mhm::store
