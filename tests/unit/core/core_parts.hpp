#pragma once
// The manager's parts wired as the manager wires them, without the Manager:
// for the tests of one part that needs the others' real behaviour (the
// request book, homing, the fault response, the housekeeping schedule).

#include <functional>
#include <string>
#include <vector>

#include "mhm/core/fault_response.hpp"
#include "mhm/core/homing.hpp"
#include "mhm/core/housekeeping_schedule.hpp"
#include "mhm/core/request_book.hpp"

namespace mhm::testing {

using namespace mhm::core;

// Keeps every status published and every note.
struct Recorded : ManagerOutputs {
  void send(const Action&) override {}
  void publish(const RequestStatus& s) override { statuses.push_back(s); }
  void note(TimeUs, const std::string& text) override { notes.push_back(text); }
  std::vector<RequestStatus> statuses;
  std::vector<std::string> notes;
};

struct CoreParts {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  Recorded out;
  TimingModel timing{cfg};
  Housekeeper housekeeper{cfg, timing};
  RequestStatistics stats{cfg.discs, 3600.0};
  UserRegistry users{cfg.users};
  HighLevelPlanner planner{cfg.columns, make_policy("fifo")};
  PlantState current = PlantState::initial(cfg);
  Plan plan{current};
  AgentService service;
  FaultPolicy faults{cfg.discs};
  LowLevelPlanner low_level{cfg, timing, plan, out};
  Executor executor{cfg, timing, plan, service, out};
  std::vector<double> popularity = std::vector<double>(static_cast<std::size_t>(cfg.discs), 1.0);
  std::function<const std::vector<double>&(TimeUs)> popular = [this](TimeUs) -> const std::vector<double>& {
    return popularity;
  };
  RouteEstimator routes{cfg, timing, plan, service, faults, housekeeper, popular};
  Homing homing{cfg, out, planner, plan, low_level, routes, faults};
  RequestBook book{cfg, out, users, stats, planner, plan, low_level, routes, faults, service, homing};
  FaultResponse response{cfg.planner, out, faults, service, plan, executor, book, homing};
  HousekeepingSchedule schedule{cfg, housekeeper, planner, plan, executor, service, low_level, popular};

  // Commits the first pending macro action of disc `d`'s column as the
  // manager would: a delivery is assigned, then expanded into the net.
  TaskId commit(DiscId d) {
    const int c = current.where(d).column;
    const MacroAction m = *planner.take(planner.pending(c).front().id);
    const Route r = *routes.route(m, 0);
    const TaskId t =
        plan.open(Task{.kind = TaskKind::Deliver, .request = m.request, .disc = m.disc, .player = r.player});
    book.assigned(m, r, t, 0);
    low_level.expand(t, r, d, 0);
    return t;
  }
};

}  // namespace mhm::testing
