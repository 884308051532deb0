#include "mhm/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <ostream>
#include <thread>

#include "mhm/sim/report.hpp"

namespace mhm::sim {

namespace fs = std::filesystem;

namespace {

// Two-sided 95 % Student t quantiles for 1..30 degrees of freedom.
double t95(int dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                 2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                 2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  return dof <= 30 ? table[dof - 1] : 1.96;
}

double gripper_mean(const SimResult& r) {
  double s = 0;
  for (double u : r.gripper_utilization) s += u;
  return r.gripper_utilization.empty() ? 0.0 : s / static_cast<double>(r.gripper_utilization.size());
}

double offered_max(const SimResult& r) {
  return r.offered_load.empty() ? 0.0 : *std::max_element(r.offered_load.begin(), r.offered_load.end());
}

std::variant<std::vector<SimSetup>, std::string> setups(const SweepSpec& spec) {
  if (spec.policies.empty()) return std::string("--policies: give at least one policy");
  if (spec.rates.empty()) return std::string("--rates: give at least one rate");
  if (spec.seeds < 1) return std::string("--seeds: must be at least 1");
  std::vector<SimSetup> out;
  for (const auto& p : spec.policies)
    for (double rate : spec.rates)
      for (int k = 0; k < spec.seeds; ++k) {
        auto s =
            make_setup(spec.plant, spec.workload, p, rate, spec.hours, spec.first_seed + static_cast<std::uint64_t>(k));
        if (auto* e = std::get_if<std::string>(&s)) return *e;
        std::get<SimSetup>(s).use_hints = spec.use_hints;
        out.push_back(std::get<SimSetup>(std::move(s)));
      }
  return out;
}

std::vector<SimResult> run_all(const std::vector<SimSetup>& jobs, unsigned threads, std::ostream& progress) {
  std::vector<SimResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mu;
  const auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      results[i] = Simulation(jobs[i]).run();
      const std::lock_guard lock(mu);
      ++done;
      progress << "\rsweep: " << done << "/" << jobs.size() << " runs (last: " << results[i].policy << " at "
               << results[i].rate_per_min << "/min, seed " << results[i].seed << ")      " << std::flush;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  progress << "\n";
  return results;
}

void write_results(const std::vector<SimResult>& runs, const fs::path& file) {
  std::ofstream o(file);
  o << "policy,rate_per_min,seed,requests,accepted,served,abandoned,abandonment_rate,abandoned_wait_s,rejected,"
       "no_post,failed,"
       "unfinished,wait_mean_s,wait_p50_s,wait_p95_s,wait_p99_s,wait_max_s,wait_lower_bound_s,bound_binding,"
       "carousel_transfers,gripper_utilization_mean,offered_load_max,device_refusals,discs_out_of_place,events,wall_s,"
       "hints,hint_hits,prefetches,prefetch_hits,prefetches_wasted\n";
  for (const auto& r : runs) {
    const auto j = to_json(r);
    o << r.policy << ',' << j["rate_per_min"] << ',' << r.seed << ',' << r.requests << ',' << r.accepted << ','
      << r.served << ',' << r.abandoned << ',' << j["abandonment_rate"] << ',' << j["abandoned_wait_s"] << ','
      << r.rejected << ',' << r.no_post << ',' << r.failed << ',' << r.unfinished << ',' << j["wait_mean_s"] << ','
      << j["wait_p50_s"] << ',' << j["wait_p95_s"] << ',' << j["wait_p99_s"] << ',' << j["wait_max_s"] << ','
      << j["wait_lower_bound_s"] << ',' << r.bound.binding << ',' << r.carousel_transfers << ',' << gripper_mean(r)
      << ',' << offered_max(r) << ',' << r.device_refusals << ',' << r.discs_out_of_place << ',' << r.events << ','
      << r.wall_s << ',' << r.hints.hints << ',' << r.hints.hint_hits << ',' << r.hints.prefetches << ','
      << r.hints.prefetch_hits << ',' << r.hints.prefetches_wasted << '\n';
  }
}

void write_summary(const std::vector<SweepPoint>& points, const fs::path& file) {
  std::ofstream o(file);
  o << "policy,rate_per_min,runs,wait_mean_s,wait_ci95_s,wait_p95_s,wait_p99_s,wait_max_s,abandonment_rate,"
       "wait_lower_bound_s\n";
  for (const auto& p : points)
    o << p.policy << ',' << p.rate_per_min << ',' << p.runs << ',' << p.wait_mean_s << ',' << p.wait_ci95_s << ','
      << p.wait_p95_s << ',' << p.wait_p99_s << ',' << p.wait_max_s << ',' << p.abandonment_rate << ',' << p.bound_s
      << '\n';
}

// The table of docs/RESULTS.md: one row per rate, each policy's mean, p95,
// p99 and max wait and abandonment, and each policy's lower bound.
void write_markdown(const SweepSpec& spec, const std::vector<SweepPoint>& points, const fs::path& file) {
  std::ofstream o(file);
  o << std::fixed << std::setprecision(1);
  o << "| rate/min |";
  for (const auto& p : spec.policies) o << ' ' << p << " mean s | p95 | p99 | max | abandoned |";
  for (const auto& p : spec.policies) o << " bound (" << p << ") s |";
  o << "\n|---|";
  for (std::size_t i = 0; i < spec.policies.size(); ++i) o << "---|---|---|---|---|---|";
  o << "\n";
  for (double rate : spec.rates) {
    o << "| " << rate << " |";
    std::vector<double> bounds;
    for (const auto& policy : spec.policies)
      for (const auto& p : points)
        if (p.policy == policy && p.rate_per_min == rate) {
          o << ' ' << p.wait_mean_s << " +- " << p.wait_ci95_s << " | " << p.wait_p95_s << " | " << p.wait_p99_s
            << " | " << p.wait_max_s << " | " << 100.0 * p.abandonment_rate << " % |";
          bounds.push_back(p.bound_s);
        }
    for (double b : bounds) o << ' ' << b << " |";
    o << "\n";
  }
}

std::string quoted(const fs::path& p) {
  std::string s = p.string(), out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// One data file per policy and a gnuplot script; mean wait with its 95 %
// band, the bound dashed, and the abandonment rate as asterisks on the right
// axis (the paper marks abandonment with an asterisk).
std::optional<std::string> plot(const SweepSpec& spec, const std::vector<SweepPoint>& points, const fs::path& dir) {
  std::string script = "set terminal pngcairo size 1100,700 font ',11' noenhanced\nset output " +
                       quoted(dir / "wait_vs_rate.png") + "\nset title \"mhm_sim: mean waiting time, workload " +
                       spec.workload.name + " (" + std::to_string(spec.seeds) + " seeds x " +
                       std::to_string(static_cast<int>(spec.hours)) +
                       " h per point, 95 % bands)\"\n"
                       "set xlabel 'arrival rate (requests per minute)'\nset ylabel 'mean waiting time (s)'\n"
                       "set y2label 'abandoned (% of accepted, *)'\nset ytics nomirror\nset y2tics\n"
                       "set y2range [0:*]\nset yrange [0:*]\nset key top left\nset grid\nplot ";
  int color = 1;
  for (const auto& policy : spec.policies) {
    const fs::path data = dir / ("plot_" + policy + ".dat");
    std::ofstream o(data);
    o << "# rate mean lo hi abandoned_pct bound\n";
    for (const auto& p : points)
      if (p.policy == policy)
        o << p.rate_per_min << ' ' << p.wait_mean_s << ' ' << p.wait_mean_s - p.wait_ci95_s << ' '
          << p.wait_mean_s + p.wait_ci95_s << ' ' << 100.0 * p.abandonment_rate << ' ' << p.bound_s << '\n';
    const std::string lc = " lc " + std::to_string(color);
    script += (color > 1 ? ", \\\n  " : "") + quoted(data) + " u 1:3:4 w filledcurves fs transparent solid 0.2" + lc +
              " notitle, '' u 1:2 w lp pt 7" + lc + " lw 2 title '" + policy + "', '' u 1:6 w l dt 2" + lc +
              " title '" + policy + " lower bound', '' u 1:5 axes x1y2 w p pt 3 ps 2" + lc + " title '" + policy +
              " abandoned %'";
    ++color;
  }
  const fs::path gp = dir / "wait_vs_rate.gp";
  std::ofstream(gp) << script << "\n";
  const std::string cmd = "gnuplot " + quoted(gp) + " 2>" + quoted(dir / "gnuplot.log");
  if (std::system(cmd.c_str()) != 0)
    return "gnuplot failed (is gnuplot installed? .ci/setup installs it); see " + (dir / "gnuplot.log").string();
  return std::nullopt;
}

}  // namespace

std::vector<SweepPoint> summarize(const std::vector<SimResult>& runs) {
  std::map<std::pair<std::string, double>, std::vector<const SimResult*>> groups;
  std::vector<std::pair<std::string, double>> order;
  for (const auto& r : runs) {
    auto key = std::make_pair(r.policy, r.rate_per_min);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<SweepPoint> points;
  for (const auto& key : order) {
    const auto& g = groups[key];
    SweepPoint p;
    p.policy = key.first;
    p.rate_per_min = key.second;
    p.runs = static_cast<int>(g.size());
    const double n = static_cast<double>(g.size());
    for (const auto* r : g) {
      p.wait_mean_s += r->wait.mean_s / n;
      p.wait_p95_s += r->wait.p95_s / n;
      p.wait_p99_s += r->wait.p99_s / n;
      p.wait_max_s = std::max(p.wait_max_s, r->wait.max_s);
      p.abandonment_rate += abandonment_rate(*r) / n;
      p.bound_s += r->bound.mean_s / n;
    }
    double var = 0;
    for (const auto* r : g) var += (r->wait.mean_s - p.wait_mean_s) * (r->wait.mean_s - p.wait_mean_s);
    if (g.size() > 1) p.wait_ci95_s = t95(p.runs - 1) * std::sqrt(var / (n - 1) / n);
    points.push_back(p);
  }
  return points;
}

std::variant<SweepOutcome, std::string> run_sweep(const SweepSpec& spec, std::ostream& progress) {
  auto jobs = setups(spec);
  if (auto* e = std::get_if<std::string>(&jobs)) return *e;
  const fs::path dir(spec.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) return "--out: cannot create directory " + spec.out_dir + ": " + ec.message();
  const auto start = std::chrono::steady_clock::now();
  const unsigned threads = spec.threads ? spec.threads : std::max(1u, std::thread::hardware_concurrency());
  SweepOutcome out;
  out.runs = run_all(std::get<std::vector<SimSetup>>(jobs), threads, progress);
  out.points = summarize(out.runs);
  write_results(out.runs, dir / "results.csv");
  write_summary(out.points, dir / "summary.csv");
  write_markdown(spec, out.points, dir / "summary.md");
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (spec.plot)
    if (auto e = plot(spec, out.points, dir)) return *e;
  return out;
}

}  // namespace mhm::sim
