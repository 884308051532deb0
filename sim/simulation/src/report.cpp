#include "mhm/sim/report.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace mhm::sim {

namespace {

double rounded(double x) { return std::round(x * 1e6) / 1e6; }

nlohmann::ordered_json rounded(const std::vector<double>& v) {
  auto a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(rounded(x));
  return a;
}

}  // namespace

double abandonment_rate(const SimResult& r) {
  return r.accepted == 0 ? 0.0 : static_cast<double>(r.abandoned) / static_cast<double>(r.accepted);
}

nlohmann::ordered_json to_json(const SimResult& r) {
  nlohmann::ordered_json j;
  j["policy"] = r.policy;
  j["workload"] = r.workload;
  j["rate_per_min"] = r.rate_per_min;
  j["seed"] = r.seed;
  j["requests"] = r.requests;
  j["accepted"] = r.accepted;
  j["served"] = r.served;
  j["abandoned"] = r.abandoned;
  j["abandonment_rate"] = rounded(abandonment_rate(r));
  j["abandoned_wait_s"] = rounded(r.abandoned_wait_s);
  j["rejected"] = r.rejected;
  j["rejections"] = r.rejections;
  j["no_post"] = r.no_post;
  j["failed"] = r.failed;
  j["unfinished"] = r.unfinished;
  j["wait_mean_s"] = rounded(r.wait.mean_s);
  j["wait_p50_s"] = rounded(r.wait.p50_s);
  j["wait_p95_s"] = rounded(r.wait.p95_s);
  j["wait_p99_s"] = rounded(r.wait.p99_s);
  j["wait_max_s"] = rounded(r.wait.max_s);
  j["wait_lower_bound_s"] = rounded(r.bound.mean_s);
  j["wait_lower_bound_gripper_s"] = rounded(r.bound.gripper_mean_s);
  j["wait_lower_bound_player_s"] = rounded(r.bound.player_mean_s);
  j["bound_binding"] = r.bound.binding;
  j["gripper_utilization"] = rounded(r.gripper_utilization);
  j["offered_load"] = rounded(r.offered_load);
  j["carousel_transfers"] = r.carousel_transfers;
  j["actions"] = r.actions;
  j["device_refusals"] = r.device_refusals;
  j["refusal_examples"] = r.refusal_examples;
  j["faults"] = r.faults;
  j["fault_examples"] = r.fault_examples;
  j["discs_out_of_place"] = r.discs_out_of_place;
  j["events"] = r.events;
  j["sim_hours"] = r.sim_hours;
  if (r.hinted_workload) {
    j["hints_used"] = r.hints_used;
    j["hints"] = r.hints.hints;
    j["hints_refused"] = r.hints.refused;
    j["hint_hits"] = r.hints.hint_hits;
    j["prefetches"] = r.hints.prefetches;
    j["prefetch_hits"] = r.hints.prefetch_hits;
    j["prefetches_wasted"] = r.hints.prefetches_wasted;
    j["prefetches_yielded"] = r.hints.prefetches_yielded;
  }
  j["wall_s"] = rounded(r.wall_s);
  return j;
}

std::string summary_text(const SimResult& r) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  o << "mhm_sim: policy " << r.policy << ", workload " << r.workload << ", " << r.rate_per_min << " requests/min for "
    << r.sim_hours << " h (seed " << r.seed << ")\n";
  o << "  requests   " << r.requests << " arrived, " << r.accepted << " accepted, " << r.served << " served, "
    << r.abandoned << " abandoned (" << 100.0 * abandonment_rate(r) << " %), " << r.rejected << " rejected, "
    << r.no_post << " found no free post, " << r.failed << " failed, " << r.unfinished << " unfinished\n";
  o << "  wait       mean " << r.wait.mean_s << " s, p50 " << r.wait.p50_s << " s, p95 " << r.wait.p95_s << " s, p99 "
    << r.wait.p99_s << " s, max " << r.wait.max_s << " s\n";
  o << "  bound      no policy beats a mean of " << r.bound.mean_s << " s for these listeners (" << r.bound.binding
    << " relaxation)\n";
  o << std::setprecision(2) << "  grippers   utilization";
  for (double u : r.gripper_utilization) o << ' ' << u;
  o << "; offered load";
  for (double u : r.offered_load) o << ' ' << u;
  o << "\n  carousel   " << r.carousel_transfers << " transfers\n";
  o << "  engine     " << r.events << " events, " << r.actions << " actions (" << r.device_refusals
    << " refused by the devices) in " << std::setprecision(3) << r.wall_s << " s wall\n";
  if (r.hinted_workload)
    o << "  hints      " << (r.hints_used ? "" : "ignored (--no-hints); ") << r.hints.hints << " accepted, "
      << r.hints.refused << " refused, " << r.hints.hint_hits << " hits; " << r.hints.prefetches << " prefetches, "
      << r.hints.prefetch_hits << " taken over, " << r.hints.prefetches_wasted << " wasted, "
      << r.hints.prefetches_yielded << " called off\n";
  for (const auto& e : r.refusal_examples) o << "  refused    " << e << "\n";
  for (const auto& e : r.fault_examples) o << "  fault      " << e << "\n";
  if (r.discs_out_of_place > 0)
    o << "  stranded   " << r.discs_out_of_place << " discs not back on a shelf after everyone left\n";
  return o.str();
}

}  // namespace mhm::sim
