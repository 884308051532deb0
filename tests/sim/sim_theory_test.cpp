// The simulator against queueing theory: with position-independent service
// times, FIFO's mean wait is the Pollaczek-Khinchine value, within the
// statistical error of the runs.
//
// Why this setup really is M/G/1 (here M/D/1):
//  - one column, so one server: its linear element;
//  - travel is free (a gripper of enormous speed and acceleration: every move
//    takes a few microseconds), so a delivery costs pick + place = S exactly,
//    wherever the disc and the player are;
//  - nobody ever stops listening within the run, so there are no return
//    trips; the gripper's only work is deliveries, one per arrival. (With
//    returns the work per arrival would be fetch + return, but the return is
//    released when the listener stops, not on arrival, and the queue would
//    not be M/G/1.) For that the column has more players and posts than the
//    run has arrivals, and every arrival asks for a disc not in use;
//  - the housekeeper is off, so the gripper never works for itself;
//  - arrivals are Poisson, and FIFO serves deliveries in arrival order.
// Waiting (accepted -> playing) = queueing delay + S + load, and the
// Pollaczek-Khinchine formula gives the mean queueing delay:
//     Wq = lambda E[S^2] / (2 (1 - rho)),  rho = lambda E[S].
// Several independent seeds give the mean and its standard error.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mhm/sim/simulation.hpp"

namespace mhm::sim {
namespace {

constexpr double kPickS = 1.5, kPlaceS = 1.5, kLoadS = 0.01;

core::PlantConfig single_server_plant(int players) {
  core::PlantConfig c;
  c.columns = 1;
  c.column.shelves = 3000;
  c.column.player_levels.clear();
  for (int p = 0; p < players; ++p) c.column.player_levels.push_back(c.column.shelves + p);
  c.gripper.v_max_m_s = 1e6;
  c.gripper.a_max_m_s2 = 1e9;
  c.gripper.pick_s = kPickS;
  c.gripper.place_s = kPlaceS;
  c.player.load_s = kLoadS;
  c.matrix.connect_s = 0.01;
  c.posts = players;
  c.discs = 3000;
  c.housekeeper.enabled = false;
  c.users.max_requests_per_window = 1000;
  auto v = core::validate(c);
  if (auto* e = std::get_if<core::ConfigError>(&v)) throw std::runtime_error(e->message());
  return std::get<core::PlantConfig>(v);
}

Workload endless_listeners() {
  Workload w;
  w.name = "theory";
  w.zipf_exponent = 0.0;
  w.listening = {Distribution::Kind::Constant, 1e7};
  w.patience = {Distribution::Kind::Never};
  w.resample_busy_discs = true;
  return w;
}

struct Replications {
  double mean{0}, standard_error{0};
};

Replications fifo_waits(double rho, double hours, int seeds, std::uint64_t first_seed) {
  const double service_s = kPickS + kPlaceS;
  const double rate_per_min = 60.0 * rho / service_s;
  const int players = static_cast<int>(rate_per_min * 60 * hours * 1.5) + 50;
  std::vector<double> means;
  for (int k = 0; k < seeds; ++k) {
    auto setup = make_setup(single_server_plant(players), endless_listeners(), "fifo", rate_per_min, hours,
                            first_seed + static_cast<std::uint64_t>(k));
    if (auto* e = std::get_if<std::string>(&setup)) throw std::runtime_error(*e);
    const SimResult r = Simulation(std::get<SimSetup>(std::move(setup))).run();
    EXPECT_EQ(r.device_refusals, 0u);
    EXPECT_EQ(r.served, r.accepted) << "everyone is served: no returns, no give-ups";
    EXPECT_EQ(r.rejected, 0u);
    EXPECT_EQ(r.carousel_transfers, 0u);
    means.push_back(r.wait.mean_s);
  }
  Replications out;
  for (double m : means) out.mean += m / seeds;
  double var = 0;
  for (double m : means) var += (m - out.mean) * (m - out.mean) / (seeds - 1);
  out.standard_error = std::sqrt(var / seeds);
  return out;
}

void expect_pollaczek_khinchine(double rho, double hours, std::uint64_t first_seed) {
  const double s = kPickS + kPlaceS;
  const double lambda = rho / s;
  const double wq = lambda * s * s / (2.0 * (1.0 - rho));  // deterministic S: E[S^2] = S^2
  const double expected = wq + s + kLoadS;
  const Replications sim = fifo_waits(rho, hours, 12, first_seed);
  // 3 standard errors, plus the small bias of starting with an empty queue.
  const double tolerance = 3.0 * sim.standard_error + 0.02 * expected;
  EXPECT_NEAR(sim.mean, expected, tolerance)
      << "rho " << rho << ": simulated " << sim.mean << " s +- " << sim.standard_error << " (1 se), P-K " << expected;
  EXPECT_LT(sim.standard_error, 0.1 * wq) << "the runs are too short to test anything";
  std::printf("rho %.2f: simulated mean wait %.3f s (se %.3f), Pollaczek-Khinchine %.3f s\n", rho, sim.mean,
              sim.standard_error, expected);
}

TEST(Theory, FifoMatchesPollaczekKhinchineAtModerateLoad) { expect_pollaczek_khinchine(0.5, 1.0, 100); }

TEST(Theory, FifoMatchesPollaczekKhinchineAtHighLoad) { expect_pollaczek_khinchine(0.8, 2.0, 200); }

}  // namespace
}  // namespace mhm::sim
