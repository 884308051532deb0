// mhm_manager: the Motion and Housekeeping Manager as a DDS process.
//   mhm_manager --config FILE [--domain N] [--transport udp|shm|default]
//               [--posts N] [--time-scale X] [--db FILE] [--rt-priority P] [--verbose]

#include <spdlog/spdlog.h>

#include "mhm/manager_dds/manager_node.hpp"
#include "mhm/manager_dds/manager_service.hpp"
#include "mhm/wire/cli.hpp"
#include "mhm/wire/signals.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mhm_manager: the Motion and Housekeeping Manager over DDS"};
  mhm::wire::CommonOptions common;
  mhm::wire::add_common_options(app, common);
  std::string db;
  app.add_option("--db", db, "SQLite store (disc locations, requests, users)");
  bool verbose = false;
  app.add_flag("--verbose", verbose, "also log each agent's first status and entry into service");
  CLI11_PARSE(app, argc, argv);  // --rt-priority takes effect here, before any thread exists

  if (verbose) spdlog::set_level(spdlog::level::debug);
  auto loaded = mhm::wire::load_config(common);
  if (const auto* err = std::get_if<std::string>(&loaded)) {
    spdlog::error("{}", *err);
    return 2;
  }
  auto& cfg = std::get<mhm::core::PlantConfig>(loaded);
  // The timeout margin absorbs transport and scheduling delays, which happen
  // in wall time: with a scaled plant it must stay that long in wall time.
  cfg.planner.timeout_margin_s *= common.time_scale;
  cfg.planner.silence_bound_s *= common.time_scale;
  cfg.planner.never_reached_after_s *= common.time_scale;
  mhm::manager_dds::StoreStart store;
  // Blocked in every thread (Fast DDS's and the store's included: so before
  // any is made) and taken on a thread of their own, so a Ctrl-C becomes an
  // ordinary Shutdown event on the manager's queue.
  mhm::wire::ShutdownSignals signals;

  if (!db.empty()) {
    auto opened = mhm::manager_dds::open_store(db, cfg);
    if (const auto* err = std::get_if<mhm::store::StoreError>(&opened)) {
      spdlog::error("{}", err->message);
      return 4;
    }
    store = std::move(std::get<mhm::manager_dds::StoreStart>(opened));
  }

  auto made = mhm::manager_dds::ManagerNode::create(mhm::wire::node_options(common, "mhm_manager", "manager"), cfg);
  if (const auto* err = std::get_if<mhm::wire::NodeError>(&made)) {
    spdlog::error("{}", err->message);
    return 3;
  }
  auto& node = *std::get<std::unique_ptr<mhm::manager_dds::ManagerNode>>(made);
  mhm::manager_dds::ServiceOptions options;
  options.time_scale = common.time_scale;
  // A restart waits for the agents' statuses up to a couple of lease periods.
  options.restart_wait_us = 3 * mhm::wire::limits_for(cfg).liveliness_lease.count() * 1000;
  options.self = node.self();
  options.lease = mhm::wire::limits_for(cfg).liveliness_lease;
  auto service = std::make_unique<mhm::manager_dds::ManagerService>(cfg, node, options, std::move(store));
  node.listen([&service](mhm::manager_dds::ManagerEvent e) { service->post(std::move(e)); });

  signals.on_signal([&service](int sig) {
    spdlog::info("signal {}: stopping", sig);
    service->post(mhm::manager_dds::Shutdown{});
  });
  spdlog::info("mhm_manager: {} columns, {} discs, domain {}, transport {}, time scale {}", cfg.columns, cfg.discs,
               common.domain, common.transport, common.time_scale);
  service->run();
  signals.stop_waiting();  // before the service it posts to goes
  // The same for the DDS listeners: a late sample (an agent stopping with
  // us) would otherwise be posted to a service already destroyed, which
  // aborted one manager after "signal 15: stopping" (docs/RESULTS.md). The
  // last replies are acknowledged first (Node::close).
  node.node().close();
  service.reset();  // the store is closed
  spdlog::shutdown();
  // Without deleting the participant (mhm/wire/node.hpp, exit_process).
  mhm::wire::exit_process(0);
}
