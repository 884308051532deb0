#pragma once
// What the dashboard knows of the plant, built from the samples it hears
// (plant snapshots, request statuses, agent statuses, commands, reports) and
// rendered as the page's JSON and as Prometheus metrics. No DDS and no clock
// here: the caller passes the samples and the wall time, so unit tests feed
// it by hand.
//
// The snapshot lacks some of what a view needs; it is derived here:
// - why an agent is out of service, when the snapshot does not say (a
//   manager that does not fill out_of_service_why): from its status (never
//   seen, liveliness lost, jammed), or an operator's action taken from this
//   dashboard;
// - where a gripper is during a move: from the Move command (its target
//   level and estimate) and the wall time since, until its report;
// - the waits' distribution, abandonment and each disc's plays: from the
//   request statuses heard.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"
#include "mhm/core/plant_geometry.hpp"
#include "mhm/core/types.hpp"
#include "mhm/wire/types.hpp"

namespace mhm::dashboard {

using WallClock = std::chrono::steady_clock;

class PlantView {
 public:
  PlantView(core::PlantConfig cfg, double time_scale);

  void on_snapshot(const wire::PlantSnapshot& s, WallClock::time_point now);
  void on_request_status(const wire::RequestStatus& s);
  void on_agent_status(const wire::AgentStatus& s);
  // The agent's status writer is gone (liveliness lost or unregistered).
  void on_agent_gone(core::AgentId agent);
  void on_command(const wire::Command& c, WallClock::time_point now);
  void on_report(const wire::Report& r);
  // An operator's service action accepted by the manager (the reason shown
  // while the agent stays out).
  void on_operator_service(core::AgentId agent, bool in_service);

  // The drawing's fixed part: /api/geometry.
  nlohmann::json geometry_json() const;
  // Everything live: /api/state and each server-sent event.
  nlohmann::json state_json(WallClock::time_point now) const;
  // Prometheus text exposition format 0.0.4.
  std::string metrics_text() const;
  // True while a gripper or the carousel moves (the page wants frequent frames).
  bool moving(WallClock::time_point now) const;

  const core::PlantConfig& config() const { return cfg_; }

 private:
  struct Motion {
    int from{0};
    int to{0};
    WallClock::time_point start{};
    std::chrono::microseconds wall_estimate{0};
    std::uint64_t action_id{0};
  };
  struct Agent {
    std::optional<wire::AgentStatus> status;
    bool gone{false};
    bool operator_out{false};
  };
  struct Request {
    wire::RequestStatus status;
    bool counted_final{false};
  };

  double drawn_level(int column, WallClock::time_point now) const;
  std::string out_of_service_reason(core::AgentId agent) const;
  bool in_service(core::AgentId agent) const;
  std::int64_t plant_now_us(WallClock::time_point now) const;
  nlohmann::json figures_json() const;

  core::PlantConfig cfg_;
  core::PlantGeometry geometry_;
  double time_scale_;
  std::optional<wire::PlantSnapshot> snapshot_;
  WallClock::time_point snapshot_at_{};
  std::set<core::AgentId> out_of_service_;
  std::map<core::AgentId, std::string> manager_why_;  // the snapshot's reasons
  std::map<core::AgentId, Agent> agents_;
  std::map<int, Motion> motions_;  // by column
  std::map<std::uint64_t, Request> requests_;
  std::deque<std::uint64_t> finals_;  // oldest first: forgotten beyond a bound
  std::vector<int> plays_of_disc_;
  // Waits of the requests heard playing, in plant seconds.
  std::deque<double> recent_waits_;
  std::vector<std::uint64_t> wait_buckets_;  // cumulative counts per kWaitBuckets bound
  std::uint64_t wait_count_{0};
  double wait_sum_s_{0.0};
  std::map<std::uint8_t, std::uint64_t> ended_by_state_;
};

}  // namespace mhm::dashboard
