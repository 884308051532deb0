#include "plan.hpp"

#include <algorithm>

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

std::string state_file(const std::string& state_dir, const std::string& process_name) {
  std::string name = process_name;
  std::replace(name.begin(), name.end(), '/', '_');
  return state_dir + "/" + name + ".state";
}

std::vector<ProcessSpec> plant_processes(const core::PlantConfig& cfg, const LaunchOptions& o) {
  std::vector<std::string> dds{"--domain", std::to_string(o.domain), "--transport", o.transport};
  for (const auto& peer : o.peers) dds.insert(dds.end(), {"--peer", peer});
  if (!o.discovery_server.empty()) dds.insert(dds.end(), {"--discovery-server", o.discovery_server});
  if (!o.security.empty()) dds.insert(dds.end(), {"--security", o.security});
  // Every process reads the plant and joins the domain.
  auto spec = [&](std::string name, const std::string& binary, std::vector<std::string> args) {
    ProcessSpec p{std::move(name), o.bin_dir + "/" + binary, std::move(args)};
    p.args.insert(p.args.end(), {"--config", o.plant_file, "--time-scale", number(o.time_scale)});
    if (o.posts) p.args.insert(p.args.end(), {"--posts", std::to_string(*o.posts)});
    p.args.insert(p.args.end(), dds.begin(), dds.end());
    return p;
  };
  // A device keeps its own record in the state directory.
  auto device = [&](std::string name, const std::string& binary, std::vector<std::string> args) {
    ProcessSpec p = spec(std::move(name), binary, std::move(args));
    if (o.state_dir) p.args.insert(p.args.end(), {"--state-file", state_file(*o.state_dir, p.name)});
    if (o.verbose) p.args.push_back("--verbose");
    if (!o.security.empty()) p.args.insert(p.args.end(), {"--identity", p.name});
    return p;
  };
  std::vector<ProcessSpec> out;
  if (!o.discovery_server_binary.empty()) {
    // The server listens on the address and port its clients are given.
    const auto colon = o.discovery_server.rfind(':');
    out.push_back({kDiscoveryServerName,
                   o.discovery_server_binary,
                   {"-i", "0", "-l", o.discovery_server.substr(0, colon), "-p", o.discovery_server.substr(colon + 1)}});
  }
  if (o.with_manager) {
    out.push_back(spec("manager", "mhm_manager", {}));
    if (o.state_dir) out.back().args.insert(out.back().args.end(), {"--db", *o.state_dir + "/mhm.db"});
    if (o.verbose) out.back().args.push_back("--verbose");
    if (!o.security.empty()) out.back().args.insert(out.back().args.end(), {"--identity", "manager"});
  }
  for (int c = 0; c < cfg.columns; ++c)
    out.push_back(device(core::to_string(core::linear_element(c)), "mhm_linear_element", {"--id", std::to_string(c)}));
  out.push_back(device(core::to_string(core::carousel()), "mhm_carousel", {}));
  for (int p = 0; p < cfg.players(); ++p)
    out.push_back(device(core::to_string(core::player(p)), "mhm_player", {"--id", std::to_string(p)}));
  out.push_back(device(core::to_string(core::switching_matrix()), "mhm_switching_matrix", {}));
  if (o.dashboard_port)
    out.push_back(spec(kDashboardName, "mhm_dashboard", {"--http", std::to_string(*o.dashboard_port)}));
  if (o.load_rate_per_min) {
    std::vector<std::string> args{"--rate", number(*o.load_rate_per_min)};
    // Without a duration the load lasts as long as the launch: the load
    // generator runs until it is stopped (it draws its arrivals as it goes
    // and keeps its waits in fixed memory, so an open end costs nothing),
    // and then prints its summary.
    if (o.load_duration_s) args.insert(args.end(), {"--duration", number(*o.load_duration_s)});
    if (o.workload) args.insert(args.end(), {"--workload", *o.workload});
    out.push_back(spec(kLoadgenName, "mhm_loadgen", args));
  }
  // In the order above: the manager first, then the agents its service needs.
  if (o.join_gap_ms > 0) {
    int turn = 0;
    for (auto& p : out)
      if (p.name != kDiscoveryServerName)
        p.args.insert(p.args.end(), {"--join-delay-ms", std::to_string(turn++ * o.join_gap_ms)});
  }
  if (o.only.empty()) return out;
  std::vector<ProcessSpec> chosen;
  for (auto& p : out) {
    const bool wanted = std::any_of(o.only.begin(), o.only.end(),
                                    [&](const std::string& prefix) { return p.name.rfind(prefix, 0) == 0; });
    if (wanted || p.name == kDiscoveryServerName) chosen.push_back(std::move(p));
  }
  return chosen;
}

}  // namespace mhm::launch
