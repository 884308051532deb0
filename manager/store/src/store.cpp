#include "mhm/store/store.hpp"

#include <atomic>

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stop_token>
#include <thread>

namespace mhm::store {

using core::DiscId;
using core::PersistedState;
using core::Place;
using core::PlaceKind;
using core::PlantState;
using core::RequestStatus;

namespace {

constexpr int kSchemaVersion = 1;

const char* const kSchema = R"(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value);
CREATE TABLE IF NOT EXISTS discs(disc INTEGER PRIMARY KEY, kind INTEGER NOT NULL, col INTEGER NOT NULL,
  idx INTEGER NOT NULL, uncertain INTEGER NOT NULL DEFAULT 0);
CREATE TABLE IF NOT EXISTS grippers(col INTEGER PRIMARY KEY, level INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS players(player INTEGER PRIMARY KEY, mode INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS connections(post INTEGER PRIMARY KEY, player INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS statistics(disc INTEGER PRIMARY KEY, raw REAL NOT NULL);
CREATE TABLE IF NOT EXISTS requests(id INTEGER PRIMARY KEY, user TEXT NOT NULL, post INTEGER NOT NULL,
  disc INTEGER NOT NULL, state INTEGER NOT NULL, reason TEXT NOT NULL, player INTEGER NOT NULL,
  accepted_at INTEGER NOT NULL, playing_at INTEGER NOT NULL, changed_at INTEGER NOT NULL,
  final INTEGER NOT NULL);
CREATE INDEX IF NOT EXISTS requests_live ON requests(final, id);
CREATE TABLE IF NOT EXISTS users(user TEXT PRIMARY KEY, active INTEGER NOT NULL, priority REAL,
  disqualified_until INTEGER NOT NULL, disqualified_because TEXT NOT NULL, attempts BLOB);
CREATE TABLE IF NOT EXISTS disqualifications(user TEXT NOT NULL, until INTEGER NOT NULL, because TEXT NOT NULL,
  PRIMARY KEY(user, until));
CREATE TABLE IF NOT EXISTS replies(client TEXT NOT NULL, seq INTEGER NOT NULL, ok INTEGER NOT NULL,
  code INTEGER NOT NULL, reason TEXT NOT NULL, request_id INTEGER NOT NULL, text TEXT NOT NULL,
  PRIMARY KEY(client, seq));
)";

std::string shape_of(const core::PlantConfig& c) {
  return "columns=" + std::to_string(c.columns) + " shelves=" + std::to_string(c.column.shelves) +
         " slots=" + std::to_string(c.carousel.slots) + " players=" + std::to_string(c.players()) +
         " posts=" + std::to_string(c.posts) + " discs=" + std::to_string(c.discs);
}

bool empty_record(const core::UserRecord& r) {
  return r.active == 0 && !r.priority && r.disqualified_until == 0 && r.attempts.empty();
}

}  // namespace

struct Store::Statements {
  Statement put_meta;
  Statement put_disc, put_gripper, put_player, put_connection, put_stat;
  Statement put_request, end_request;
  Statement put_user, delete_user, put_disqualification;
  Statement count_final, prune_final;
  Statement put_reply, prune_replies;
};

Store::Store(Database db, std::string path, const core::PlantConfig& cfg, StoreOptions options)
    : db_(std::move(db)), path_(std::move(path)), cfg_(cfg), options_(options) {}

// Checkpoints the WAL from its own connection and thread, PASSIVE: it never
// waits for, nor blocks, the manager's writes (https://sqlite.org/wal.html,
// "Checkpointing"). A crash mid-checkpoint is safe: the WAL still holds
// every committed frame. It waits for a quiet moment (no commit for
// `kQuiet`, for at most one more period): commits come in bursts, and one
// that meets the checkpoint's fsyncs may wait for the file system.
//
// The first write after a complete checkpoint restarts the WAL from its
// start and syncs the new WAL header (SQLite does so even with
// synchronous=NORMAL): 0.5-1 ms here, measured as one request in four
// taking a millisecond more when the manager's own commit paid it. So the
// checkpointer makes that write itself, in the quiet moment it chose.
class Store::Checkpointer {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr auto kQuiet = std::chrono::milliseconds(50);

  Checkpointer(Database db, std::chrono::milliseconds period)
      : db_(std::move(db)), thread_([this, period](std::stop_token stop) { run(stop, period); }) {}
  ~Checkpointer() {
    thread_.request_stop();
    wake_.notify_all();
  }
  // Called by the committing thread after each commit.
  void committed() { last_commit_.store(Clock::now().time_since_epoch().count(), std::memory_order_relaxed); }

 private:
  Clock::duration since_commit() const {
    return Clock::now() - Clock::time_point(Clock::duration(last_commit_.load(std::memory_order_relaxed)));
  }
  void run(std::stop_token stop, std::chrono::milliseconds period) {
    // A library's thread takes no process signal: a SIGTERM meant for the
    // manager's own handling would otherwise kill it here by default action.
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, nullptr);
    std::unique_lock lock(mutex_);
    const auto sleep = [&](Clock::duration d) { wake_.wait_for(lock, stop, d, [] { return false; }); };
    Clock::rep checkpointed = 0;  // the last commit already checkpointed
    for (;;) {
      sleep(period);
      if (stop.stop_requested()) return;
      if (last_commit_.load(std::memory_order_relaxed) == checkpointed) continue;  // nothing new
      for (const auto give_up = Clock::now() + period;
           !stop.stop_requested() && since_commit() < kQuiet && Clock::now() < give_up;) {
        sleep(kQuiet - since_commit());
      }
      if (stop.stop_requested()) return;
      const Clock::rep upto = last_commit_.load(std::memory_order_relaxed);
      if (checkpoint_all()) {
        restart_log();
        checkpointed = upto;
      }
    }
  }
  // True when every frame of the WAL is now in the database.
  bool checkpoint_all() {
    Statement c = db_.prepare("PRAGMA wal_checkpoint(PASSIVE)");  // busy, frames in the log, frames checkpointed
    return c.step() && c.integer(0) == 0 && c.integer(1) > 0 && c.integer(1) == c.integer(2);
  }
  void restart_log() {
    // Busy past the timeout (the manager is writing): its own commit restarts the log then.
    if (db_.exec("BEGIN IMMEDIATE")) return;
    // Never left open: an open write transaction here would hold off the manager's commits.
    if (db_.exec("INSERT OR REPLACE INTO meta(key, value) VALUES('wal_restarted', 1)") || db_.exec("COMMIT"))
      db_.exec("ROLLBACK");
  }
  Database db_;
  std::atomic<Clock::rep> last_commit_{0};
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::jthread thread_;  // last: it stops and joins before the connection closes
};

Store::~Store() {
  checkpointer_.reset();
  if (open_) rollback();
}

std::variant<std::unique_ptr<Store>, StoreError> Store::open(const std::string& path, const core::PlantConfig& cfg,
                                                             StoreOptions options) {
  std::string error;
  auto db = Database::open(path, error);
  if (!db) return StoreError{error};
  std::unique_ptr<Store> s(new Store(std::move(*db), path, cfg, options));
  if (auto e = s->create_schema()) return *e;
  if (auto e = s->check_shape()) return *e;
  s->prepare();
  std::string ignored;
  // SQLite's own checkpoint stays as a backstop at 10x its default (a
  // PASSIVE checkpoint may stop short while an operator's sqlite3 reads), so
  // the WAL stays bounded even if the background one keeps falling behind;
  // journal_size_limit shrinks the file back after such a burst.
  if (auto second = Database::open(path, ignored); second && !second->exec("PRAGMA synchronous=NORMAL") &&
                                                   !s->db_.exec("PRAGMA wal_autocheckpoint=10000;"
                                                                " PRAGMA journal_size_limit=67108864")) {
    s->checkpointer_ = std::make_unique<Checkpointer>(std::move(*second), options.checkpoint_period);
  }  // else SQLite checkpoints on the committing thread, as by default
  return s;
}

std::optional<StoreError> Store::create_schema() {
  // WAL: readers (an operator's sqlite3) never block the manager, and a
  // killed writer leaves the last committed transaction intact. NORMAL sync
  // survives a process crash; only a power cut may lose the last commits.
  if (auto e = db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;")) return StoreError{path_ + ": " + *e};
  if (auto e = db_.exec(kSchema)) return StoreError{path_ + ": cannot create the schema: " + *e};
  return std::nullopt;
}

std::optional<StoreError> Store::check_shape() {
  Statement get = db_.prepare("SELECT value FROM meta WHERE key=?");
  get.bind(1, std::string("shape"));
  if (get.step()) {
    const std::string stored = get.text(0);
    if (stored != shape_of(cfg_))
      return StoreError{path_ + ": written for a plant of " + stored + ", the config has " + shape_of(cfg_)};
    return std::nullopt;
  }
  Statement put = db_.prepare("INSERT INTO meta(key, value) VALUES(?, ?)");
  put.bind(1, std::string("shape")).bind(2, shape_of(cfg_));
  if (!put.run()) return StoreError{path_ + ": " + put.error()};
  put.bind(1, std::string("schema")).bind(2, std::int64_t{kSchemaVersion});
  if (!put.run()) return StoreError{path_ + ": " + put.error()};
  return std::nullopt;
}

void Store::prepare() {
  st_ = std::make_unique<Statements>();
  st_->put_meta = db_.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)");
  st_->put_disc = db_.prepare("INSERT OR REPLACE INTO discs(disc, kind, col, idx, uncertain) VALUES(?,?,?,?,?)");
  st_->put_gripper = db_.prepare("INSERT OR REPLACE INTO grippers(col, level) VALUES(?,?)");
  st_->put_player = db_.prepare("INSERT OR REPLACE INTO players(player, mode) VALUES(?,?)");
  st_->put_connection = db_.prepare("INSERT OR REPLACE INTO connections(post, player) VALUES(?,?)");
  st_->put_stat = db_.prepare("INSERT OR REPLACE INTO statistics(disc, raw) VALUES(?,?)");
  st_->put_request = db_.prepare(
      "INSERT OR REPLACE INTO requests(id, user, post, disc, state, reason, player, accepted_at, playing_at,"
      " changed_at, final) VALUES(?,?,?,?,?,?,?,?,?,?,?)");
  st_->end_request = db_.prepare("UPDATE requests SET final=1 WHERE id=?");
  st_->put_user = db_.prepare(
      "INSERT OR REPLACE INTO users(user, active, priority, disqualified_until, disqualified_because, attempts)"
      " VALUES(?,?,?,?,?,?)");
  st_->delete_user = db_.prepare("DELETE FROM users WHERE user=?");
  st_->put_disqualification =
      db_.prepare("INSERT OR IGNORE INTO disqualifications(user, until, because) VALUES(?,?,?)");
  st_->put_reply = db_.prepare(
      "INSERT OR REPLACE INTO replies(client, seq, ok, code, reason, request_id, text) VALUES(?,?,?,?,?,?,?)");
  st_->prune_replies = db_.prepare("DELETE FROM replies WHERE rowid <= (SELECT MAX(rowid) FROM replies) - ?");
  st_->count_final = db_.prepare("SELECT COUNT(*) FROM requests WHERE final=1");
  st_->prune_final = db_.prepare(
      "DELETE FROM requests WHERE final=1 AND id IN (SELECT id FROM requests WHERE final=1 ORDER BY id LIMIT ?)");
}

// ------------------------------------------------------------- transactions
void Store::begin() {
  if (open_) return;
  // IMMEDIATE: take the write lock now, so the commit cannot fail on a lock.
  if (!db_.exec("BEGIN IMMEDIATE")) open_ = true;
}

void Store::rollback() {
  if (!open_) return;
  db_.exec("ROLLBACK");
  open_ = false;
  ended_.clear();
  users_.clear();
  replies_.clear();
  last_.reset();  // what the file holds is no longer known exactly: write all next time
}

std::optional<StoreError> Store::failed(const std::string& what) {
  const std::string why = db_.last_error();
  rollback();
  return StoreError{path_ + ": " + what + ": " + why};
}

std::optional<StoreError> Store::commit(const PersistedState& state) {
  begin();
  if (!open_) return StoreError{path_ + ": cannot begin a transaction: " + db_.last_error()};
  if (!write(state)) return failed("write");
  if (auto e = db_.exec("COMMIT")) return failed("commit");
  open_ = false;
  ++commits_;
  if (checkpointer_) checkpointer_->committed();
  last_ = state;
  ended_.clear();
  users_.clear();
  replies_.clear();
  return std::nullopt;
}

void Store::request_changed(const RequestStatus& status) {
  if (core::is_final(status.state)) ended_[status.id] = status;
}

void Store::user_changed(const core::UserRecord& record) { users_[record.user] = record; }

void Store::reply_given(const GivenReply& reply) { replies_.push_back(reply); }

std::vector<GivenReply> Store::replies() {
  Statement get =
      db_.prepare("SELECT client, seq, ok, code, reason, request_id, text FROM replies ORDER BY rowid DESC LIMIT ?");
  get.bind(1, static_cast<std::int64_t>(options_.replies));
  std::vector<GivenReply> out;
  while (get.step()) {
    out.push_back({get.text(0), static_cast<std::uint64_t>(get.integer(1)), get.integer(2) != 0,
                   static_cast<int>(get.integer(3)), get.text(4), static_cast<std::uint64_t>(get.integer(5)),
                   get.text(6)});
  }
  std::reverse(out.begin(), out.end());
  return out;
}

bool Store::write_replies() {
  for (const GivenReply& r : replies_) {
    auto& put = st_->put_reply;
    put.bind(1, r.client).bind(2, static_cast<std::int64_t>(r.seq)).bind(3, std::int64_t{r.ok ? 1 : 0});
    put.bind(4, std::int64_t{r.code}).bind(5, r.reason).bind(6, static_cast<std::int64_t>(r.request_id));
    if (!put.bind(7, r.text).run()) return false;
  }
  return true;
}

bool Store::write(const PersistedState& s) {
  return write_plant(s.plant, s.uncertain) && write_statistics(s.statistics) && write_requests(s.requests) &&
         write_users(s.users) && write_replies() && write_meta(s) && prune();
}

bool Store::write_plant(const PlantState& p, const std::vector<DiscId>& uncertain) {
  const PlantState* was = last_ ? &last_->plant : nullptr;
  const std::set<DiscId> now_uncertain(uncertain.begin(), uncertain.end());
  const std::set<DiscId> was_uncertain =
      last_ ? std::set<DiscId>(last_->uncertain.begin(), last_->uncertain.end()) : std::set<DiscId>{};
  for (DiscId d = 0; d < p.discs(); ++d) {
    const Place w = p.where(d);
    const bool u = now_uncertain.contains(d);
    if (was && was->where(d) == w && was_uncertain.contains(d) == u) continue;
    auto& put = st_->put_disc;
    put.bind(1, std::int64_t{d}).bind(2, std::int64_t{static_cast<int>(w.kind)}).bind(3, std::int64_t{w.column});
    if (!put.bind(4, std::int64_t{w.index}).bind(5, std::int64_t{u ? 1 : 0}).run()) return false;
  }
  for (int c = 0; c < p.columns(); ++c) {
    if (was && was->gripper_level(c) == p.gripper_level(c)) continue;
    if (!st_->put_gripper.bind(1, std::int64_t{c}).bind(2, std::int64_t{p.gripper_level(c)}).run()) return false;
  }
  for (int k = 0; k < p.players(); ++k) {
    if (was && was->player_mode(k) == p.player_mode(k)) continue;
    const auto mode = std::int64_t{static_cast<int>(p.player_mode(k))};
    if (!st_->put_player.bind(1, std::int64_t{k}).bind(2, mode).run()) return false;
  }
  for (int post = 0; post < p.posts(); ++post) {
    if (was && was->post_player(post) == p.post_player(post)) continue;
    if (!st_->put_connection.bind(1, std::int64_t{post}).bind(2, std::int64_t{p.post_player(post)}).run()) return false;
  }
  return true;
}

bool Store::write_statistics(const std::vector<double>& raw) {
  const std::vector<double>* was = last_ ? &last_->statistics : nullptr;
  for (std::size_t d = 0; d < raw.size(); ++d) {
    if (was && d < was->size() && (*was)[d] == raw[d]) continue;
    if (!st_->put_stat.bind(1, static_cast<std::int64_t>(d)).bind(2, raw[d]).run()) return false;
  }
  return true;
}

bool Store::write_request(const RequestStatus& s, bool final_state) {
  auto& put = st_->put_request;
  put.bind(1, static_cast<std::int64_t>(s.id)).bind(2, s.user).bind(3, std::int64_t{s.post});
  put.bind(4, std::int64_t{s.disc}).bind(5, std::int64_t{static_cast<int>(s.state)}).bind(6, s.reason);
  put.bind(7, std::int64_t{s.player}).bind(8, s.accepted_at).bind(9, s.playing_at).bind(10, s.changed_at);
  return put.bind(11, std::int64_t{final_state ? 1 : 0}).run();
}

bool Store::write_requests(const std::vector<RequestStatus>& live) {
  if (!last_ && db_.exec("UPDATE requests SET final=1 WHERE final=0")) return false;
  std::map<core::RequestId, const RequestStatus*> was;
  if (last_)
    for (const RequestStatus& r : last_->requests) was[r.id] = &r;
  for (const RequestStatus& r : live) {
    auto it = was.find(r.id);
    const bool same = it != was.end() && it->second->state == r.state && it->second->reason == r.reason &&
                      it->second->player == r.player && it->second->changed_at == r.changed_at &&
                      it->second->playing_at == r.playing_at;
    if (it != was.end()) was.erase(it);
    if (!same && !write_request(r, false)) return false;
  }
  for (const auto& [id, r] : ended_)
    if (!write_request(r, true)) return false;
  // Left the live set without a final status seen (should not happen): still not live.
  for (const auto& [id, r] : was)
    if (!ended_.contains(id) && !st_->end_request.bind(1, static_cast<std::int64_t>(id)).run()) return false;
  return true;
}

bool Store::write_user(const core::UserRecord& r) {
  if (empty_record(r)) return st_->delete_user.bind(1, r.user).run();
  auto& put = st_->put_user;
  put.bind(1, r.user).bind(2, std::int64_t{r.active});
  if (r.priority)
    put.bind(3, *r.priority);
  else
    put.bind_null(3);
  put.bind(4, r.disqualified_until).bind(5, r.disqualified_because);
  if (!put.bind(6, std::vector<std::int64_t>(r.attempts.begin(), r.attempts.end())).run()) return false;
  if (r.disqualified_until == 0) return true;
  return st_->put_disqualification.bind(1, r.user).bind(2, r.disqualified_until).bind(3, r.disqualified_because).run();
}

bool Store::write_users(const std::vector<core::UserRecord>& all) {
  if (!last_) {
    // What the file holds is not known: replace it with the whole set.
    if (db_.exec("DELETE FROM users")) return false;
    return std::all_of(all.begin(), all.end(), [this](const core::UserRecord& r) { return write_user(r); });
  }
  for (const auto& [user, r] : users_)
    if (!write_user(r)) return false;
  return true;
}

bool Store::write_meta(const PersistedState& s) {
  auto& put = st_->put_meta;
  if (!put.bind(1, std::string("next_request")).bind(2, static_cast<std::int64_t>(s.next_request)).run()) return false;
  if (!put.bind(1, std::string("next_action")).bind(2, static_cast<std::int64_t>(s.next_action)).run()) return false;
  if (!put.bind(1, std::string("statistics_reference")).bind(2, s.statistics_reference).run()) return false;
  if (!put.bind(1, std::string("carousel_angle")).bind(2, s.plant.carousel_angle()).run()) return false;
  return put.bind(1, std::string("state")).bind(2, std::int64_t{1}).run();
}

bool Store::prune() {
  if (commits_ % 1000 != 999) return true;
  if (!st_->prune_replies.bind(1, static_cast<std::int64_t>(options_.replies)).run()) return false;
  std::int64_t n = 0;
  if (st_->count_final.step()) n = st_->count_final.integer(0);
  st_->count_final.reset();
  const auto keep = static_cast<std::int64_t>(options_.history);
  if (n <= keep) return true;
  return st_->prune_final.bind(1, n - keep).run();
}

}  // namespace mhm::store
