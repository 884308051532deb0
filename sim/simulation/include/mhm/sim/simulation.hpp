#pragma once
// The manager core run against the simulated plant in virtual time. It wires
// engine, devices and core::Manager through the ManagerOutputs seam exactly
// as the DDS adapter does: Manager::send -> Device::begin -> an event at its
// end -> Manager::on_report; a refusal becomes a failed report; the manager
// is ticked at next_wakeup(). Simulated users arrive from the workload's
// trace, stop after their listening time and give up after their patience.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/high_level_planner.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/sim/clientele.hpp"
#include "mhm/sim/devices.hpp"
#include "mhm/sim/engine.hpp"
#include "mhm/sim/lower_bound.hpp"
#include "mhm/sim/workload.hpp"

namespace mhm::sim {

struct SimSetup {
  core::PlantConfig plant;  // validated; planner.policy is replaced by `policy`
  Workload workload;
  std::string policy{"spt"};
  double rate_per_min{1.0};
  double hours{1.0};
  std::uint64_t seed{1};
  // After the last arrival, how long requests still waiting may take to be
  // served or to give up before the run ends (counted as unfinished).
  double drain_hours{2.0};
  // The workload's hints reach the manager (mhm_sim --no-hints: they are
  // drawn, so the trace is the same, and never sent).
  bool use_hints{true};
};

struct WaitStats {
  double mean_s{0}, p50_s{0}, p95_s{0}, p99_s{0}, max_s{0};
};

struct SimResult {
  std::string policy;
  std::string workload;
  double rate_per_min{0};
  std::uint64_t seed{0};
  std::uint64_t requests{0};  // arrivals
  std::uint64_t accepted{0};
  std::uint64_t served{0};  // reached playing
  std::uint64_t abandoned{0};
  double abandoned_wait_s{0.0};  // time lost by the users who gave up: acceptance to giving up, summed
  std::uint64_t rejected{0};     // refused by the manager
  std::uint64_t no_post{0};      // found every listening post taken
  std::uint64_t failed{0};
  std::uint64_t unfinished{0};                      // still waiting when the run ended
  std::map<std::string, std::uint64_t> rejections;  // by reason code
  WaitStats wait;
  std::vector<double> gripper_utilization;  // per column, busy share of the run
  std::vector<double> offered_load;         // per column, least gripper work per second
  std::uint64_t carousel_transfers{0};
  std::uint64_t actions{0};
  std::uint64_t device_refusals{0};           // physically impossible commands: planner bugs
  std::vector<std::string> refusal_examples;  // the first few, with agent, time and reason
  std::uint64_t faults{0};                    // faults the manager noticed (timeouts, failed reports)
  std::vector<std::string> fault_examples;    // the first few of the manager's notes on them
  // Discs not back on a shelf once every user has gone and the plant has had
  // time to come to rest: a disc stranded in a gripper or on a tray.
  std::uint64_t discs_out_of_place{0};
  std::uint64_t events{0};
  double sim_hours{0};
  double wall_s{0};
  WaitBound bound;
  // Hints (only reported for a workload with a hints section).
  bool hinted_workload{false};
  bool hints_used{false};
  core::HintCounts hints;
};

class Simulation final : private core::ManagerOutputs {
 public:
  explicit Simulation(SimSetup setup);
  ~Simulation() override;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  SimResult run();

  // For tests.
  const PhysicalPlant& plant() const { return plant_; }
  const core::Manager& manager() const { return *manager_; }
  Device& device(AgentId id);

 private:
  struct Listener;

  void send(const core::Action& command) override;
  void publish(const core::RequestStatus& status) override;
  void note(core::TimeUs now, const std::string& text) override;

  void schedule(TimeUs at, EventPriority p, std::function<void()> fn);
  void sync_wakeup();
  void arrive(const Arrival& a);
  void browse(const Arrival& a, DiscId disc);
  DiscId choose_disc(const Arrival& a);
  UserId user_for(const Arrival& a);
  std::pair<core::Result<core::RequestId>, int> play_at_a_free_post(const UserId& user, DiscId disc, TimeUs now);
  BoundRequest bound_inputs(DiscId disc) const;
  double reach_s(int column, int level) const;
  void give_up(core::RequestId id);
  void started_playing(Listener& l);
  void ended(Listener& l, core::RequestState s);
  void action_ended(const core::Action& a);
  void report(const core::Action& a, bool ok, std::string reason);
  void come_to_rest(TimeUs after);
  SimResult collect(double wall_s) const;

  SimSetup setup_;
  PhysicalPlant plant_;
  std::vector<std::unique_ptr<Device>> devices_;
  Engine engine_;
  AsFastAsPossible pacing_;
  Popularity popularity_;
  Rng rng_;
  Clientele clientele_;  // who the arrivals are, and who is here
  std::unique_ptr<core::Manager> manager_;

  std::vector<int> free_posts_;  // a stack, lowest on top
  std::vector<int> disc_users_;  // listeners per disc (for resampling)
  std::unordered_map<core::RequestId, std::unique_ptr<Listener>> listeners_;
  std::size_t waiting_{0};
  EventId wakeup_event_{0};
  TimeUs wakeup_at_{core::kNever};
  TimeUs last_tick_{-1};

  SimResult counts_;
  std::vector<double> waits_s_;
  std::vector<BoundRequest> served_bounds_;
  // Each gripper's latest action: the level it leaves the gripper at and its
  // end, for the reach of the bound.
  struct Motion {
    int to{0};
    TimeUs until{0};
  };
  std::vector<Motion> motion_;
  std::vector<TimeUs> gripper_busy_;
  std::vector<TimeUs> measured_busy_;
  TimeUs measured_end_{0};
  std::vector<double> offered_work_s_;
};

// Applies the workload's overrides to the plant, sets the policy and checks
// everything; the error text names the file, the key and the problem.
std::variant<SimSetup, std::string> make_setup(const core::PlantConfig& plant, const Workload& w,
                                               const std::string& policy, double rate_per_min, double hours,
                                               std::uint64_t seed);

}  // namespace mhm::sim
