// The store on a real file in a temporary folder: a round trip of a running
// manager's state, atomic transactions (an uncommitted one, or a writer
// SIGKILLed in the middle of a commit, leaves the previous state), and
// refusals of a file that does not fit the plant.

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <fstream>
#include <thread>

#include "library.hpp"
#include "persisted_eq.hpp"
#include "temp_dir.hpp"

namespace mhm::testing {
namespace {

std::unique_ptr<store::Store> open_store(const std::string& path, const PlantConfig& cfg,
                                         store::StoreOptions options = {}) {
  auto s = store::Store::open(path, cfg, options);
  if (auto* e = std::get_if<store::StoreError>(&s)) {
    ADD_FAILURE() << e->message;
    return nullptr;
  }
  return std::move(std::get<std::unique_ptr<store::Store>>(s));
}

PersistedState load(const std::string& path, const PlantConfig& cfg) {
  auto s = open_store(path, cfg);
  auto l = s->load();
  if (auto* e = std::get_if<store::StoreError>(&l)) ADD_FAILURE() << e->message;
  if (std::holds_alternative<store::NoState>(l)) ADD_FAILURE() << "no state";
  auto* p = std::get_if<PersistedState>(&l);
  return p ? *p : PersistedState{};
}

RequestStatus ended(RequestId id) {
  RequestStatus r;
  r.id = id;
  r.user = "u";
  r.state = RequestState::Done;
  r.reason = "stopped";
  return r;
}

PersistedState without_empty_users(PersistedState p) {
  std::erase_if(p.users, [](const UserRecord& r) {
    return r.active == 0 && !r.priority && r.disqualified_until == 0 && r.attempts.empty();
  });
  return p;
}

TEST(Store, ANewFileHoldsNoState) {
  TempDir dir;
  auto s = open_store(dir.file("new.db"), small_config());
  EXPECT_TRUE(std::holds_alternative<store::NoState>(s->load()));
}

TEST(Store, ARunningManagersStateSurvivesTheRoundTripAtEveryStep) {
  TempDir dir;
  const PlantConfig cfg = small_config();
  const std::string path = dir.file("mhm.db");
  Library lib(cfg, path);
  lib.start();
  const TimeUs t0 = lib.plant().now();
  for (int u = 0; u < 12; ++u)
    (void)lib.call([&](Manager& m) { return m.play({"u" + std::to_string(u), u, u * 37 % 480}, t0); });
  lib.call([&](Manager& m) { return m.set_priority("u3", 2.5, t0); });
  // A flood: u0 crosses its limits and is disqualified (attempts kept too).
  for (int i = 0; i < 20; ++i) (void)lib.call([&](Manager& m) { return m.play({"u0", 0, 400}, t0); });
  for (int step = 0; step < 40; ++step) {
    lib.plant().advance(from_seconds(3));
    if (step == 20) (void)lib.call([&](Manager& m) { return m.stop("u5", lib.plant().now()); });
    const PersistedState now = without_empty_users(lib.manager().persisted(lib.plant().now()));
    expect_same(load(path, cfg), now);
    if (HasFailure()) FAIL() << "at step " << step;
  }
  EXPECT_GT(lib.store().commits(), 40u);
}

// A store whose checkpointer runs every 20 ms, with the factory layout committed.
struct CheckpointedStore {
  TempDir dir;
  PlantConfig cfg = small_config();
  std::string path = dir.file("mhm.db");
  PersistedState state;
  std::unique_ptr<store::Store> s;
  CheckpointedStore() {
    store::StoreOptions options;
    options.checkpoint_period = std::chrono::milliseconds(20);
    s = open_store(path, cfg, options);
    state.plant = PlantState::initial(cfg);
    if (s && s->commit(state)) ADD_FAILURE() << "the first commit failed";
  }
};

TEST(Store, TheWalIsCheckpointedOffTheCommittingThread) {
  CheckpointedStore c;
  ASSERT_TRUE(c.s);
  auto& [dir, cfg, path, state, s] = c;
  // The committing connection never checkpoints itself (that fsync would
  // sit before the commands of the call that filled the WAL).
  // The background connection copies the committed frames into the main file.
  const auto in_main_file = [&] {
    sqlite3_stmt* st = nullptr;
    // A fresh read of the main file only: immutable=1 ignores the WAL.
    sqlite3* main_only = nullptr;
    const std::string uri = "file:" + path + "?immutable=1";
    if (sqlite3_open_v2(uri.c_str(), &main_only, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) != SQLITE_OK) {
      sqlite3_close(main_only);
      return 0;
    }
    int n = 0;
    if (sqlite3_prepare_v2(main_only, "SELECT COUNT(*) FROM discs", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(main_only);
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (in_main_file() < cfg.discs && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(in_main_file(), cfg.discs);
  s.reset();  // stops the checkpointer; returns at once
}

// The WAL header's checkpoint sequence number (https://sqlite.org/fileformat.html,
// "WAL File Format": big-endian, bytes 12-15) changes each time the log restarts.
std::uint32_t wal_restarts(const std::string& db_path) {
  std::ifstream wal(db_path + "-wal", std::ios::binary);
  unsigned char h[16] = {};
  if (!wal.read(reinterpret_cast<char*>(h), sizeof h)) return 0;
  return (std::uint32_t{h[12]} << 24) | (std::uint32_t{h[13]} << 16) | (std::uint32_t{h[14]} << 8) | h[15];
}

TEST(Store, TheCheckpointerRestartsTheLogSoTheManagersCommitDoesNot) {
  CheckpointedStore c;
  ASSERT_TRUE(c.s);
  auto& [dir, cfg, path, state, s] = c;
  const std::uint32_t before = wal_restarts(path);
  // A complete checkpoint, then the checkpointer's own write restarts the
  // log (and pays for syncing its new header).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (wal_restarts(path) == before && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::uint32_t restarted = wal_restarts(path);
  ASSERT_NE(restarted, before) << "the checkpointer never restarted the log";
  // The manager's next commit appends to the restarted log: no new header.
  // (The checkpointer waits for 50 ms without a commit before its next turn.)
  state.plant.set_carousel_angle(72.0);
  ASSERT_FALSE(s->commit(state).has_value());
  EXPECT_EQ(wal_restarts(path), restarted);
}

TEST(Store, EndedRequestsStayAsHistoryButAreNotRestarted) {
  TempDir dir;
  const std::string path = dir.file("mhm.db");
  Library lib(small_config(), path);
  lib.start();
  const RequestId id = accepted(lib.call([&](Manager& m) { return m.play({"ann", 3, 42}, lib.plant().now()); }));
  lib.plant().advance(from_seconds(60));
  accepted(lib.call([&](Manager& m) { return m.stop("ann", lib.plant().now()); }));
  const auto kept = lib.store().request(id);
  ASSERT_TRUE(kept.has_value());
  EXPECT_EQ(kept->state, RequestState::Done);
  EXPECT_EQ(kept->reason, "stopped by the user");
  EXPECT_TRUE(load(path, small_config()).requests.empty());
}

// What a test writer commits as its k-th state: every disc moved, every
// statistic changed, so a torn transaction could not go unnoticed.
PersistedState numbered_state(const PlantConfig& cfg, int k) {
  PersistedState s;
  s.plant = PlantState::empty(cfg);
  const int shelves = cfg.shelves();
  for (DiscId d = 0; d < cfg.discs; ++d) {
    const int i = (d + k) % shelves;
    s.plant.put(d, shelf_place(i % cfg.columns, i / cfg.columns));
  }
  for (int c = 0; c < cfg.columns; ++c) s.plant.set_gripper_level(c, k % cfg.column.shelves);
  s.statistics.assign(static_cast<std::size_t>(cfg.discs), 0.0);
  for (std::size_t d = 0; d < s.statistics.size(); ++d) s.statistics[d] = k + 0.001 * static_cast<double>(d);
  s.statistics_reference = k;
  s.next_request = static_cast<RequestId>(k + 1);
  RequestStatus r;
  r.id = static_cast<RequestId>(k);
  r.user = "writer";
  r.post = 0;
  r.disc = k % cfg.discs;
  r.reason = "state " + std::to_string(k);
  s.requests.push_back(r);
  return s;
}

TEST(Store, AWriterKilledAtRandomInstantsAlwaysLeavesAWholeCommittedState) {
  TempDir dir;
  const PlantConfig cfg = small_config();
  const std::string path = dir.file("mhm.db");
  std::mt19937 rng(7);
  int from = 0;
  for (int round = 0; round < 8; ++round) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      auto opened = store::Store::open(path, cfg);
      auto& s = *std::get<std::unique_ptr<store::Store>>(opened);
      (void)s.load();
      for (int k = from;; ++k) (void)s.commit(numbered_state(cfg, k));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<>(20, 120)(rng)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    auto s = open_store(path, cfg);
    auto loaded = s->load();
    ASSERT_FALSE(std::holds_alternative<store::StoreError>(loaded)) << std::get<store::StoreError>(loaded).message;
    if (std::holds_alternative<store::NoState>(loaded)) continue;  // killed before its first commit
    const auto& got = std::get<PersistedState>(loaded);
    const int k = static_cast<int>(got.next_request) - 1;
    ASSERT_GE(k, from - 1) << "a committed state was lost";
    PersistedState want = numbered_state(cfg, k);
    // Each state's one live request: the previous ones were ended by the next commits.
    expect_same(got, want);
    if (HasFailure()) FAIL() << "round " << round << ": state " << k << " torn";
    from = k + 1;
  }
  EXPECT_GT(from, 8) << "the writer barely committed";
}

TEST(Store, ATransactionNotCommittedLeavesThePreviousState) {
  TempDir dir;
  const PlantConfig cfg = small_config();
  const std::string path = dir.file("mhm.db");
  {
    auto s = open_store(path, cfg);
    ASSERT_FALSE(s->commit(numbered_state(cfg, 3)));
  }
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Another writer's transaction, written to the WAL and never committed.
    sqlite3* db = nullptr;
    sqlite3_open(path.c_str(), &db);
    sqlite3_exec(db, "BEGIN IMMEDIATE; UPDATE discs SET kind=0; UPDATE meta SET value=99 WHERE key='next_request';",
                 nullptr, nullptr, nullptr);
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  expect_same(load(path, cfg), numbered_state(cfg, 3));

  // And the store's own rollback.
  auto s = open_store(path, cfg);
  (void)s->load();
  s->begin();
  s->request_changed(ended(3));
  s->rollback();
  expect_same(load(path, cfg), numbered_state(cfg, 3));
}

TEST(Store, RefusesAFileWrittenForAnotherPlant) {
  TempDir dir;
  const std::string path = dir.file("mhm.db");
  { open_store(path, small_config()); }
  PlantConfig bigger = small_config();
  bigger.columns = 8;
  auto s = store::Store::open(path, bigger);
  ASSERT_TRUE(std::holds_alternative<store::StoreError>(s));
  const std::string msg = std::get<store::StoreError>(s).message;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("columns=5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("columns=8"), std::string::npos) << msg;
}

TEST(Store, RefusesACorruptRowWithWhatIsWrong) {
  TempDir dir;
  const PlantConfig cfg = small_config();
  const std::string path = dir.file("mhm.db");
  { ASSERT_FALSE(open_store(path, cfg)->commit(numbered_state(cfg, 1))); }
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "UPDATE discs SET col=77 WHERE disc=12", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  auto l = open_store(path, cfg)->load();
  ASSERT_TRUE(std::holds_alternative<store::StoreError>(l));
  EXPECT_NE(std::get<store::StoreError>(l).message.find("disc row 12"), std::string::npos)
      << std::get<store::StoreError>(l).message;
}

TEST(Store, HistoryOfEndedRequestsIsBounded) {
  TempDir dir;
  const PlantConfig cfg = small_config();
  auto s = open_store(dir.file("mhm.db"), cfg, store::StoreOptions{.history = 50});
  PersistedState st = numbered_state(cfg, 0);
  st.requests.clear();
  for (RequestId id = 1; id <= 3000; ++id) {
    s->begin();
    s->request_changed(ended(id));
    ASSERT_FALSE(s->commit(st));
  }
  EXPECT_FALSE(s->request(100).has_value()) << "old history pruned";
  EXPECT_TRUE(s->request(2990).has_value()) << "recent history kept";
}

}  // namespace
}  // namespace mhm::testing
