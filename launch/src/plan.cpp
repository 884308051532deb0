#include "plan.hpp"

#include "mhm/wire/qos.hpp"

namespace mhm::launch {

namespace {

std::string number(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

std::vector<ProcessSpec> plant_processes(const core::PlantConfig& cfg, const LaunchOptions& o) {
  const std::vector<std::string> dds{"--domain", std::to_string(o.domain), "--transport", o.transport};
  auto spec = [&](std::string name, const std::string& binary, std::vector<std::string> args, bool with_plant) {
    ProcessSpec p{std::move(name), o.bin_dir + "/" + binary, std::move(args)};
    if (with_plant) {
      p.args.insert(p.args.end(), {"--config", o.plant_file, "--time-scale", number(o.time_scale)});
    }
    p.args.insert(p.args.end(), dds.begin(), dds.end());
    return p;
  };
  std::vector<ProcessSpec> out;
  if (o.with_manager) out.push_back(spec("manager", "mhm_manager", {}, true));
  for (int c = 0; c < cfg.columns; ++c)
    out.push_back(spec(core::to_string(core::linear_element(c)), "mhm_linear_element", {"--id", std::to_string(c)}, true));
  out.push_back(spec(core::to_string(core::carousel()), "mhm_carousel", {}, true));
  for (int p = 0; p < cfg.players(); ++p)
    out.push_back(spec(core::to_string(core::player(p)), "mhm_player", {"--id", std::to_string(p)}, true));
  out.push_back(spec(core::to_string(core::switching_matrix()), "mhm_switching_matrix", {}, true));
  if (o.load_rate_per_min) {
    std::vector<std::string> args{"--rate", number(*o.load_rate_per_min)};
    // Without a duration the load lasts a day of wall time. (The day was
    // chosen when the load generator drew its whole trace before its first
    // request; it now draws as it goes, so a longer default would cost
    // nothing up front.)
    args.insert(args.end(), {"--duration", number(o.load_duration_s.value_or(24.0 * 3600))});
    if (o.workload) args.insert(args.end(), {"--workload", *o.workload});
    out.push_back(spec("loadgen", "mhm_loadgen", args, true));
  }
  return out;
}

}  // namespace mhm::launch
