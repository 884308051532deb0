#pragma once
// A grid of runs (policies x rates x seeds) on every core, written as
// DIR/results.csv (one row per run), DIR/summary.csv (per policy and rate:
// means over the seeds with 95 % confidence intervals), DIR/summary.md (the
// same as a markdown table) and
// DIR/wait_vs_rate.png (gnuplot), the paper's Fig. 2.

#include <iosfwd>
#include <string>
#include <variant>
#include <vector>

#include "mhm/sim/simulation.hpp"

namespace mhm::sim {

struct SweepSpec {
  core::PlantConfig plant;
  Workload workload;
  std::vector<std::string> policies;
  std::vector<double> rates;
  int seeds{5};
  std::uint64_t first_seed{1};
  double hours{24.0};
  std::string out_dir;
  unsigned threads{0};  // 0: one per core
  bool plot{true};
  bool use_hints{true};  // false: --no-hints
};

struct SweepPoint {
  std::string policy;
  double rate_per_min{0};
  int runs{0};
  double wait_mean_s{0}, wait_ci95_s{0};
  double wait_p95_s{0}, wait_p99_s{0}, wait_max_s{0};
  double abandonment_rate{0};
  double bound_s{0};
};

struct SweepOutcome {
  std::vector<SimResult> runs;
  std::vector<SweepPoint> points;
  double wall_s{0};
};

// Runs the grid; an error text when an argument or file is wrong (nothing
// is run then) or the outputs cannot be written.
std::variant<SweepOutcome, std::string> run_sweep(const SweepSpec& spec, std::ostream& progress);

std::vector<SweepPoint> summarize(const std::vector<SimResult>& runs);

}  // namespace mhm::sim
