#pragma once
// The manager's store (DESIGN.md section 3): disc locations, the plant's
// other state (gripper levels, carousel angle, players, connections),
// accepted requests and their status, users and their disqualifications, and
// request statistics, in one SQLite file in WAL mode.
//
// Writing follows the Manager's calls: begin() before a call, the hooks of
// StoreOutputs during it, commit(manager.persisted(now)) after it. Each call
// is one transaction, so a crash at any instant leaves the state as it was
// after some whole Manager call. commit() writes only what changed since the
// previous commit (it keeps a copy of what it last wrote).

#include <cstdint>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/store/sqlite.hpp"

namespace mhm::store {

struct StoreError {
  std::string message;  // the file and what is wrong
};

struct NoState {};  // a new store: nothing to restart from

// The manager's answer to one request of a client (its name and sequence
// number): a request sent again, after a restart or a lost reply, is the
// same request and gets the same answer, never a second service.
struct GivenReply {
  std::string client;
  std::uint64_t seq{0};
  bool ok{false};
  int code{0};
  std::string reason;
  std::uint64_t request_id{0};
  std::string text;
};

using Loaded = std::variant<NoState, core::PersistedState, StoreError>;

struct StoreOptions {
  // Ended requests kept as history (what `sqlite3 FILE` shows an operator);
  // older ones are pruned so the file stays bounded.
  std::size_t history{20'000};
  // How often a background connection copies the WAL into the database
  // (a checkpoint, which fsyncs). On the committing thread, SQLite's own
  // automatic checkpoint put that fsync, 10-30 ms on a busy disk, before
  // the commands of whichever Manager call filled the WAL. Each complete
  // checkpoint also costs a restart of the log (a synced header) and may
  // meet a commit: rarely, so its cost is shared by many commits; the WAL
  // grows some 10-20 KB a commit meanwhile.
  std::chrono::milliseconds checkpoint_period{10'000};
  // The latest answers kept (GivenReply); a client sends a request again
  // within seconds, so these cover minutes of requests.
  std::size_t replies{4096};
};

class Store {
 public:
  static std::variant<std::unique_ptr<Store>, StoreError> open(const std::string& path, const core::PlantConfig& cfg,
                                                               StoreOptions options = {});
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // What the file holds (the last committed state), checked against the plant's shape.
  Loaded load();

  // --- one transaction per Manager call
  void begin();
  std::optional<StoreError> commit(const core::PersistedState& state);
  void rollback();
  bool in_transaction() const { return open_; }
  // Hooks (StoreOutputs calls them); what they give is written at the next commit.
  void request_changed(const core::RequestStatus& status);
  void user_changed(const core::UserRecord& record);
  // The answer of the request the open transaction handles, kept with its effect.
  void reply_given(const GivenReply& reply);
  // The latest `StoreOptions::replies` answers, oldest first.
  std::vector<GivenReply> replies();

  // --- for operators and tests
  std::optional<core::RequestStatus> request(core::RequestId id);  // final ones too, while in history
  std::vector<core::Place> disc_locations();                       // by disc id
  std::uint64_t commits() const { return commits_; }
  const std::string& path() const { return path_; }

 private:
  Store(Database db, std::string path, const core::PlantConfig& cfg, StoreOptions options);
  std::optional<StoreError> create_schema();
  std::optional<StoreError> check_shape();
  void prepare();
  bool write(const core::PersistedState& s);
  bool write_plant(const core::PlantState& p, const std::vector<core::DiscId>& uncertain);
  bool write_statistics(const std::vector<double>& raw);
  bool write_requests(const std::vector<core::RequestStatus>& live);
  bool write_request(const core::RequestStatus& s, bool final_state);
  bool write_meta(const core::PersistedState& s);
  bool write_users(const std::vector<core::UserRecord>& all);
  bool write_user(const core::UserRecord& r);
  bool write_replies();
  bool prune();
  std::optional<StoreError> failed(const std::string& what);

  Database db_;
  std::string path_;
  core::PlantConfig cfg_;
  StoreOptions options_;
  bool open_{false};
  std::uint64_t commits_{0};
  // What the file holds, to write differences only; nullopt: write all.
  std::optional<core::PersistedState> last_;
  std::map<core::RequestId, core::RequestStatus> ended_;  // final statuses seen in this transaction
  std::map<core::UserId, core::UserRecord> users_;        // user records changed in this transaction
  std::vector<GivenReply> replies_;                       // answers given in this transaction
  struct Statements;
  std::unique_ptr<Statements> st_;
  class Checkpointer;
  std::unique_ptr<Checkpointer> checkpointer_;
};

}  // namespace mhm::store
