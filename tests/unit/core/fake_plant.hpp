#pragma once
// A unit-test stand-in for the plant: a truth PlantState, a virtual clock and
// an event list. Every command is checked against the truth when it starts
// (agent idle, carousel not rotating under an engaged gripper) and applied
// when it ends, so a planner bug shows up as a failed report and a recorded
// violation. The real simulated devices live in sim/; this is the mock the
// core's unit tests are allowed.

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "mhm/core/manager.hpp"
#include "mhm/core/timing.hpp"

namespace mhm::testing {

using namespace mhm::core;

class FakePlant : public ManagerOutputs {
 public:
  explicit FakePlant(const PlantConfig& cfg) : cfg_(cfg), timing_(cfg), truth_(PlantState::initial(cfg)) {}

  void attach(Manager& m) { manager_ = &m; }
  // The manager is gone (killed): actions in flight still end in the truth,
  // their reports are lost.
  void detach() { manager_ = nullptr; }
  // Every call into the manager (a report, a tick) runs inside `wrap`, e.g.
  // one store transaction per call.
  void wrap_calls(std::function<void(const std::function<void()>&)> wrap) { wrap_ = std::move(wrap); }

  // ManagerOutputs
  void send(const Action& a) override {
    sent_.push_back(a);
    if (cut_.contains(a.agent) && cut_[a.agent].lose_commands) return;  // never reaches it
    if (busy_.contains(a.agent)) violation("two actions at once on " + to_string(a.agent));
    if (a.agent.kind == AgentKind::Carousel && !engaged_.empty())
      violation("rotate while a gripper is engaged with the carousel");
    if (a.agent.kind == AgentKind::LinearElement && a.place.kind == PlaceKind::CarouselSlot) {
      if (busy_.contains(carousel())) violation("carousel pick/place while it rotates");
      engaged_.insert(a.agent.index);
    }
    busy_.insert(a.agent);
    TimeUs d = a.estimate;
    if (a.kind == ActionKind::Move) d = timing_.move(truth_.gripper_level(a.agent.index), a.level);
    if (a.kind == ActionKind::Rotate) d = timing_.rotate(truth_.carousel_angle(), a.angle_deg);
    events_.push(Event{now_ + d, seq_++, a});
  }
  void publish(const RequestStatus& s) override { statuses_.push_back(s); }
  void note(TimeUs, const std::string& text) override { notes_.push_back(text); }

  // Runs events (and manager ticks) until `until` or until nothing is left.
  void run_until(TimeUs until) {
    while (true) {
      const TimeUs wake = manager_ ? manager_->next_wakeup() : kNever;
      const TimeUs next_event = events_.empty() ? kNever : events_.top().at;
      const TimeUs t = std::min(wake, next_event);
      if (t == kNever || t > until) break;
      now_ = std::max(now_, t);
      if (next_event <= wake) {
        const Event e = events_.top();
        events_.pop();
        finish(e.action);
      } else {
        call([&] { manager_->tick(now_); });
      }
    }
    now_ = std::max(now_, until == kNever ? now_ : until);
  }
  void run_all() { run_until(kNever); }

  TimeUs now() const { return now_; }
  void advance(TimeUs dt) { run_until(now_ + dt); }
  const PlantState& truth() const { return truth_; }
  const std::vector<std::string>& violations() const { return violations_; }
  const std::vector<Action>& sent() const { return sent_; }
  const std::vector<RequestStatus>& statuses() const { return statuses_; }
  const std::vector<std::string>& notes() const { return notes_; }
  bool idle() const { return events_.empty(); }
  // The last published status of a request.
  const RequestStatus* last(RequestId id) const {
    for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it)
      if (it->id == id) return &*it;
    return nullptr;
  }
  // Makes the next action of `agent` fail.
  void fail_next(AgentId agent) { fail_.insert(agent); }
  // Makes every action on disc `d` fail, as when the devices disagree with
  // the manager about where it is.
  void refuse_disc(DiscId d) { refused_disc_ = d; }
  // Makes the next action of `agent` never end.
  void hang_next(AgentId agent) { hang_.insert(agent); }
  // The next action of `kind` to end does so in the truth, but its report is
  // lost, as when the manager dies just before hearing it.
  void lose_next_report(ActionKind kind) { lose_.insert(kind); }
  int reports_lost() const { return reports_lost_; }
  // `agent`'s link is cut: it goes on with what it has, its reports held up
  // (and, with `lose_commands`, what is sent to it lost) until heal().
  void cut(AgentId agent, bool lose_commands = false) { cut_[agent] = Cut{lose_commands, {}}; }
  // The link is back: the reports held up, for the test to deliver (a short
  // cut: they are resent) or not (past the participant lease: lost).
  std::vector<ActionReport> heal(AgentId agent) {
    auto held = std::move(cut_[agent].held);
    cut_.erase(agent);
    return held;
  }
  bool busy(AgentId agent) const { return busy_.contains(agent); }
  // The truth as before `agent`'s latest end (its process died before it
  // wrote its record: the device stands as the record says).
  void undo_last(AgentId agent) { truth_ = before_.at(agent); }

 private:
  struct Cut {
    bool lose_commands{false};
    std::vector<ActionReport> held;
  };
  struct Event {
    TimeUs at;
    std::uint64_t seq;
    Action action;
    bool operator>(const Event& o) const { return at != o.at ? at > o.at : seq > o.seq; }
  };

  void violation(const std::string& what) { violations_.push_back(what); }

  void finish(const Action& a) {
    busy_.erase(a.agent);
    if (a.agent.kind == AgentKind::LinearElement) engaged_.erase(a.agent.index);
    ActionReport r{a.id, a.agent, true, ""};
    if (hang_.erase(a.agent) > 0) return;
    if (fail_.erase(a.agent) > 0 || (a.disc == refused_disc_ && a.disc != kNoDisc)) {
      r.ok = false;
      r.reason = "injected failure";
    } else if (before_.insert_or_assign(a.agent, truth_); auto err = truth_.apply(a)) {
      violation(to_string(a.agent) + " " + to_string(a.kind) + ": " + *err);
      r.ok = false;
      r.reason = *err;
    }
    if (r.ok && lose_.erase(a.kind) > 0) {
      ++reports_lost_;
      return;
    }
    if (auto c = cut_.find(a.agent); c != cut_.end()) return c->second.held.push_back(r);
    if (manager_) call([&] { manager_->on_report(r, now_); });
  }

  void call(const std::function<void()>& f) {
    if (wrap_)
      wrap_(f);
    else
      f();
  }

  PlantConfig cfg_;
  TimingModel timing_;
  PlantState truth_;
  Manager* manager_{nullptr};
  std::function<void(const std::function<void()>&)> wrap_;
  TimeUs now_{0};
  std::uint64_t seq_{0};
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events_;
  std::set<AgentId> busy_;
  std::set<int> engaged_;
  std::set<AgentId> fail_;
  DiscId refused_disc_{kNoDisc};
  std::set<AgentId> hang_;
  std::set<ActionKind> lose_;
  std::map<AgentId, Cut> cut_;
  std::map<AgentId, PlantState> before_;
  int reports_lost_{0};
  std::vector<std::string> violations_;
  std::vector<Action> sent_;
  std::vector<RequestStatus> statuses_;
  std::vector<std::string> notes_;
};

inline PlantConfig small_config() {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  cfg.housekeeper.enabled = false;
  return cfg;
}

inline RequestId accepted(const Result<RequestId>& r) {
  if (const auto* rej = std::get_if<Rejection>(&r)) {
    ADD_FAILURE() << "rejected: " << rej->reason;
    return 0;
  }
  return std::get<RequestId>(r);
}

}  // namespace mhm::testing
