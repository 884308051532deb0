#pragma once
// A manager with its store, over a fake plant, that a test can kill at any
// instant (the Manager and the Store destroyed without stopping, an open
// transaction lost) and restart from the file plus the plant's truth: the
// same steps mhm_manager takes after a SIGKILL, without processes.

#include <map>
#include <memory>
#include <random>
#include <string>

#include "fake_plant.hpp"
#include "mhm/store/store.hpp"
#include "mhm/store/store_outputs.hpp"

namespace mhm::testing {

class Library {
 public:
  Library(const PlantConfig& cfg, std::string db) : cfg_(cfg), db_(std::move(db)), plant_(cfg) {}
  ~Library() { kill(); }

  // Starts from the store (a new one: the factory layout) and the plant's truth.
  void start() {
    auto opened = store::Store::open(db_, cfg_);
    ASSERT_TRUE(std::holds_alternative<std::unique_ptr<store::Store>>(opened))
        << std::get<store::StoreError>(opened).message;
    store_ = std::move(std::get<std::unique_ptr<store::Store>>(opened));
    outputs_ = std::make_unique<store::StoreOutputs>(plant_, *store_);
    auto loaded = store_->load();
    ASSERT_FALSE(std::holds_alternative<store::StoreError>(loaded)) << std::get<store::StoreError>(loaded).message;
    outputs_->begin();
    if (const auto* stored = std::get_if<PersistedState>(&loaded))
      manager_ = std::make_unique<Manager>(cfg_, *outputs_, plant_.now(), *stored, plant_.truth());
    else
      manager_ = std::make_unique<Manager>(cfg_, *outputs_, plant_.now(), plant_.truth());
    ASSERT_FALSE(outputs_->end(*manager_, plant_.now()));
    plant_.attach(*manager_);
    plant_.wrap_calls([this](const std::function<void()>& f) { outputs_->transact(*manager_, plant_.now(), f); });
    ++starts_;
  }

  // SIGKILL: nothing more is written; what was held back is never sent.
  void kill() {
    plant_.detach();
    plant_.wrap_calls(nullptr);
    manager_.reset();
    outputs_.reset();
    store_.reset();
  }

  // Killed in the middle of a call: its transaction and outputs are lost.
  template <class Call>
  void kill_during(Call&& call) {
    outputs_->begin();
    call(*manager_);
    kill();
  }

  // While the manager is down the agents finish what they were doing.
  void down_for(TimeUs dt) {
    plant_.run_all();
    plant_.advance(dt);
  }

  // One user call as one transaction.
  template <class Call>
  auto call(Call&& c) {
    decltype(c(*manager_)) result{};
    outputs_->transact(*manager_, plant_.now(), [&] { result = c(*manager_); });
    return result;
  }

  FakePlant& plant() { return plant_; }
  Manager& manager() { return *manager_; }
  store::Store& store() { return *store_; }
  bool running() const { return manager_ != nullptr; }
  int starts() const { return starts_; }

 private:
  PlantConfig cfg_;
  std::string db_;
  FakePlant plant_;
  std::unique_ptr<store::Store> store_;
  std::unique_ptr<store::StoreOutputs> outputs_;
  std::unique_ptr<Manager> manager_;
  int starts_{0};
};

}  // namespace mhm::testing
