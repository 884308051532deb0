// mhm_sim: the manager core against the simulated plant in virtual time.
//   mhm_sim run   --config FILE --workload FILE --policy NAME --rate R --hours H --seed S [--json] [--no-hints]
//   mhm_sim sweep --config FILE --workload FILE --policies a,b --rates r1,r2 --seeds N --out DIR
// Bad arguments or files: a message naming what is wrong, exit code 2.

// g++ 12 sees a null dereference inside CLI11's own string splitting (a
// false positive in a system header); the rest of our code keeps the warning.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <iostream>

#include "mhm/core/config.hpp"
#include "mhm/sim/report.hpp"
#include "mhm/sim/simulation.hpp"
#include "mhm/sim/sweep.hpp"
#include "mhm/sim/workload.hpp"

namespace {

using namespace mhm;

constexpr int kBadInput = 2;

struct Inputs {
  std::string config, workload;
  std::optional<double> rate;
  double hours{24.0};
};

struct Loaded {
  core::PlantConfig plant;
  sim::Workload workload;
};

std::variant<Loaded, std::string> load(const Inputs& in) {
  auto plant = core::load_plant_config(in.config);
  if (auto* e = std::get_if<core::ConfigError>(&plant)) return e->message();
  auto w = sim::load_workload(in.workload);
  if (auto* e = std::get_if<sim::WorkloadError>(&w)) return e->message();
  return Loaded{std::get<core::PlantConfig>(plant), std::get<sim::Workload>(w)};
}

int fail(const std::string& why) {
  std::cerr << "mhm_sim: " << why << "\n";
  return kBadInput;
}

void common_options(CLI::App& cmd, Inputs& in) {
  cmd.add_option("--config", in.config, "plant file (launch/plant.yaml)")->required()->check(CLI::ExistingFile);
  cmd.add_option("--workload", in.workload, "workload file (sim/workloads/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd.add_option("--hours", in.hours, "simulated hours of arrivals per run")->check(CLI::PositiveNumber);
}

int run(const Inputs& in, const std::string& policy, std::uint64_t seed, bool json, bool no_hints) {
  auto loaded = load(in);
  if (auto* e = std::get_if<std::string>(&loaded)) return fail(*e);
  auto& l = std::get<Loaded>(loaded);
  auto setup = sim::make_setup(l.plant, l.workload, policy, in.rate.value_or(l.workload.rate_per_min), in.hours, seed);
  if (auto* e = std::get_if<std::string>(&setup)) return fail(*e);
  std::get<sim::SimSetup>(setup).use_hints = !no_hints;
  const sim::SimResult r = sim::Simulation(std::get<sim::SimSetup>(std::move(setup))).run();
  if (json)
    std::cout << sim::to_json(r).dump(2) << "\n";
  else
    std::cout << sim::summary_text(r);
  return 0;
}

int sweep(const Inputs& in, sim::SweepSpec spec) {
  auto loaded = load(in);
  if (auto* e = std::get_if<std::string>(&loaded)) return fail(*e);
  auto& l = std::get<Loaded>(loaded);
  spec.plant = l.plant;
  spec.workload = l.workload;
  spec.hours = in.hours;
  auto out = sim::run_sweep(spec, std::cerr);
  if (auto* e = std::get_if<std::string>(&out)) return fail(*e);
  const auto& o = std::get<sim::SweepOutcome>(out);
  std::cout << "mhm_sim sweep: " << o.runs.size() << " runs in " << o.wall_s << " s wall; wrote " << spec.out_dir
            << "/results.csv, summary.csv" << (spec.plot ? ", wait_vs_rate.png" : "") << "\n";
  std::cout << "policy,rate_per_min,wait_mean_s,wait_ci95_s,wait_p99_s,abandonment_rate,wait_lower_bound_s\n";
  for (const auto& p : o.points)
    std::cout << p.policy << ',' << p.rate_per_min << ',' << p.wait_mean_s << ',' << p.wait_ci95_s << ','
              << p.wait_p99_s << ',' << p.abandonment_rate << ',' << p.bound_s << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mhm_sim: the Motion and Housekeeping Manager against a simulated plant, in virtual time"};
  app.require_subcommand(1);

  Inputs run_in;
  std::string policy = "spt";
  std::uint64_t seed = 1;
  bool json = false;
  bool no_hints = false;
  CLI::App* run_cmd = app.add_subcommand("run", "one run; prints JSON with --json, else a summary");
  common_options(*run_cmd, run_in);
  run_cmd->add_option("--policy", policy, "planner policy (fifo, spt, ...)");
  run_cmd->add_option("--rate", run_in.rate, "arrivals per minute (default: the workload's)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--seed", seed, "seed of the arrival trace and popularity");
  run_cmd->add_flag("--json", json, "print the result as JSON");
  run_cmd->add_flag("--no-hints", no_hints, "the workload's hints are drawn (same trace) and never sent");

  Inputs sweep_in;
  sim::SweepSpec spec;
  spec.policies = {"fifo", "spt"};
  bool no_plot = false;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "policies x rates x seeds on every core; CSV and plot");
  common_options(*sweep_cmd, sweep_in);
  sweep_cmd->add_option("--policies", spec.policies, "comma-separated policies")->delimiter(',');
  sweep_cmd->add_option("--rates", spec.rates, "comma-separated arrival rates per minute")
      ->delimiter(',')
      ->required()
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--seeds", spec.seeds, "seeds per point (1..N)")->check(CLI::Range(1, 1000));
  sweep_cmd->add_option("--out", spec.out_dir, "output directory")->required();
  sweep_cmd->add_option("--threads", spec.threads, "worker threads (default: one per core)");
  sweep_cmd->add_flag("--no-plot", no_plot, "skip the gnuplot figure");
  bool sweep_no_hints = false;
  sweep_cmd->add_flag("--no-hints", sweep_no_hints, "the workload's hints are drawn (same trace) and never sent");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  if (*run_cmd) return run(run_in, policy, seed, json, no_hints);
  spec.plot = !no_plot;
  spec.use_hints = !sweep_no_hints;
  return sweep(sweep_in, spec);
}
