#include "mhm/wire/cli.hpp"

#include "mhm/wire/agent_status.hpp"

#include <sched.h>

#include <cerrno>
#include <cstring>

namespace mhm::wire {

void add_common_options(CLI::App& app, CommonOptions& o, unsigned which, bool config_required) {
  if (which & static_cast<unsigned>(CommonFlag::Dds)) {
    app.add_option("--domain", o.domain, "DDS domain id")
        ->envname("MHM_DOMAIN")
        ->check(CLI::Range(0, kMaxDomain))
        ->capture_default_str();
    app.add_option("--transport", o.transport, "udp (any host, container), shm (one host), default (Fast DDS's)")
        ->check(CLI::IsMember({"udp", "shm", "default"}))
        ->capture_default_str();
    auto* peer = app.add_option("--peer", o.peers,
                                "unicast initial peer (IPv4 or host name), repeatable: multicast off, this "
                                "host's addresses added");
    app.add_option("--discovery-server", o.discovery_server,
                   "ADDR:PORT of a Fast DDS Discovery Server (fast-discovery-server -i 0): no multicast")
        ->envname("MHM_DISCOVERY_SERVER")
        ->excludes(peer)
        ->check([](const std::string& v) {
          auto parsed = parse_server_address(v);
          auto* err = std::get_if<std::string>(&parsed);
          return err ? *err : std::string();
        });
    // Checked at start (Node::create names the missing file), not here: a
    // directory that exists may still lack this process's identity.
    app.add_option("--security", o.security,
                   "DDS Security from this launch/make-pki.sh directory: only its identities join, each with its "
                   "permissions, all traffic encrypted")
        ->envname("MHM_SECURITY");
    app.add_option("--identity", o.identity, "the identity in the --security directory (default: the process's own)");
    app.add_option("--join-delay-ms", o.join_delay_ms,
                   "wait this long before joining the domain, so that processes started together authenticate in "
                   "turns (mhm_launch --security and its compose file give each its turn)")
        ->envname("MHM_JOIN_DELAY_MS")
        ->check(CLI::Range(0, 600000));
  }
  if (which & static_cast<unsigned>(CommonFlag::Config)) {
    auto* opt = app.add_option("--config", o.config, "plant file (launch/plant.yaml)")->check(CLI::ExistingFile);
    if (config_required) opt->required();
    // Every process of a plant must agree on its posts (the manager refuses
    // a post it does not know, the switching matrix cannot connect one), so
    // a workload's posts reach them all as this flag, not as a second file.
    app.add_option("--posts", o.posts, "listening posts, replacing the plant file's")->check(CLI::PositiveNumber);
  }
  if (which & static_cast<unsigned>(CommonFlag::Realtime)) {
    // On a host shared with other processes a device waits for the
    // manager's time slice, a manager for an agent's (docs/DEPLOY.md).
    app.add_option("--rt-priority", o.rt_priority,
                   "run every thread SCHED_FIFO at this priority (needs root or CAP_SYS_NICE)")
        ->check(CLI::Range(1, 99))
        ->each([](const std::string& value) {
          if (auto err = enter_realtime(std::stoi(value))) throw CLI::ValidationError("--rt-priority", *err);
        });
  }
  if (which & static_cast<unsigned>(CommonFlag::TimeScale)) {
    app.add_option("--time-scale", o.time_scale, "run simulated devices X times faster (50 = fifty times)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
  }
}

std::optional<std::string> enter_realtime(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) return std::nullopt;
  return "cannot run SCHED_FIFO at priority " + std::to_string(priority) + ": " + std::strerror(errno) +
         " (needs root or CAP_SYS_NICE)";
}

NodeOptions node_options(const CommonOptions& o, const std::string& participant_name, const std::string& own_identity) {
  NodeOptions n;
  n.name = participant_name;
  n.security_dir = o.security;
  n.identity = !o.identity.empty() ? o.identity : !own_identity.empty() ? own_identity : participant_name;
  n.domain = o.domain;
  n.join_delay = std::chrono::milliseconds(o.join_delay_ms);
  n.transport = parse_transport(o.transport).value_or(Transport::Udp);
  n.initial_peers = o.peers;
  n.discovery_server = o.discovery_server;
  return n;
}

namespace {

// An agent's status lists its links with each peer (mhm.idl EndpointMatch,
// kMaxStatusMatched) besides its managers: a gripper has the other grippers,
// the carousel and its column's players. Kept below the bound with room for
// a few managers and participants killed within a participant lease.
std::optional<std::string> fits_the_wire(const core::PlantConfig& cfg) {
  const int peers = cfg.columns + cfg.players_per_column();
  constexpr int kRoom = 8;
  if (peers + kRoom > static_cast<int>(kMaxStatusMatched))
    return "columns + players per column is " + std::to_string(peers) + ": at most " +
           std::to_string(kMaxStatusMatched - kRoom) + " over DDS (an agent's status lists its peers)";
  return std::nullopt;
}

}  // namespace

std::variant<core::PlantConfig, std::string> load_config(const CommonOptions& o) {
  auto loaded = core::load_plant_config(o.config);
  if (auto* err = std::get_if<core::ConfigError>(&loaded)) return err->message();
  auto cfg = std::get<core::PlantConfig>(std::move(loaded));
  if (o.posts) {
    cfg.posts = *o.posts;
    auto checked = core::validate(std::move(cfg));
    if (auto* err = std::get_if<core::ConfigError>(&checked)) return err->message() + " (with --posts)";
    cfg = std::get<core::PlantConfig>(std::move(checked));
  }
  if (auto why = fits_the_wire(cfg)) return o.config + ": " + *why;
  return cfg;
}

}  // namespace mhm::wire
