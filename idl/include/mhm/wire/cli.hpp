#pragma once
// The flags every mhm process shares, spelled once (CLI11):
//   --domain N        DDS domain 0..232 (else $MHM_DOMAIN, else 0)
//   --transport T     udp (default) | shm | default
//   --peer ADDR       unicast initial peer (repeatable; the own host's
//                     addresses are added, and multicast is off)
//   --discovery-server ADDR:PORT   a Fast DDS Discovery Server (id 0)
//                     instead (else $MHM_DISCOVERY_SERVER)
//   --config FILE     the plant (launch/plant.yaml)
//   --posts N         listening posts, replacing the plant file's (a
//                     workload's posts: mhm_launch --workload passes them)
//   --time-scale X    simulated devices run X times faster than real
//   --security DIR    DDS Security on, from launch/make-pki.sh's DIR (else
//                     $MHM_SECURITY): authentication, access control and
//                     encryption of everything on the bus
//   --identity NAME   the identity (DIR/NAME/) this process proves; default:
//                     the process's own (its agent name, manager, ...)
//   --join-delay-ms N wait N ms before joining the domain (else
//                     $MHM_JOIN_DELAY_MS): a secured plant's processes that
//                     start together authenticate in turns

#include <optional>
#include <string>
#include <variant>
#include <vector>

// CLI11's inlined string code trips g++ 12's -Wnull-dereference (a false
// positive in CLI::detail::split); the warning stays on for our own code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include "mhm/core/config.hpp"
#include "mhm/wire/node.hpp"

namespace mhm::wire {

struct CommonOptions {
  int domain{0};
  std::string transport{"udp"};
  std::vector<std::string> peers;
  std::string discovery_server;  // ADDR:PORT
  std::string security;          // a make-pki.sh directory; empty: no DDS Security
  std::string identity;          // empty: the process's own
  int join_delay_ms{0};          // wait before joining the domain (a secured start in turns)
  std::string config;
  std::optional<int> posts;  // replaces the plant file's
  double time_scale{1.0};
  int rt_priority{0};  // SCHED_FIFO priority, 0: the default scheduling
};

enum class CommonFlag : std::uint8_t { Dds = 1, Config = 2, TimeScale = 4, Realtime = 8 };
inline constexpr unsigned kAllFlags = 15;

// Makes the calling thread SCHED_FIFO at `priority`, and so every thread it
// makes later (Fast DDS's, a store's): `--rt-priority` calls it while the
// command line is parsed, before any thread exists. Error text on failure.
std::optional<std::string> enter_realtime(int priority);

// Adds the shared flags (the set `which` asks for) to `app`.
void add_common_options(CLI::App& app, CommonOptions& o, unsigned which = kAllFlags, bool config_required = true);

// The NodeOptions of these flags; the domain and transport were validated by
// CLI11 already. `own_identity` is the identity proved without --identity
// (empty: the participant's name).
NodeOptions node_options(const CommonOptions& o, const std::string& participant_name,
                         const std::string& own_identity = {});

// Loads --config with --posts applied; the error names the file, key and
// problem.
std::variant<core::PlantConfig, std::string> load_config(const CommonOptions& o);

}  // namespace mhm::wire
