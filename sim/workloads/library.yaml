# library: the paper's public CD library. Users listen to whole discs
# (about 40 minutes), so the 15 players are the bottleneck and the grippers
# are mostly idle; the planner's order matters little here.
# docs/WORKLOADS.md explains every key.
name: library
description: full listening in a public library; the players are the bottleneck
rate_per_min: 0.3           # Poisson arrivals; mhm_sim --rate overrides it
popularity:
  zipf_exponent: 0.8
  drift_period_h: 6.0       # tastes move from Mahler to Sinatra over the day
  drift_ranks: 20
listening:
  distribution: lognormal
  mean_s: 2400.0            # 40 min on average, a long tail of whole operas
  sigma: 0.5
patience:
  distribution: lognormal
  mean_s: 1200.0            # twenty minutes on average
  sigma: 0.6
priorities:
  - {factor: 1.0, share: 0.95}
  - {factor: 0.5, share: 0.05}  # researchers with a reservation
over_requesting:
  share: 0.01
  users: 2
population: 600             # library members: a visit is by one of them who is not already here
resample_busy_discs: true   # the catalogue shows discs in use; the user picks another
posts: 60                   # listening posts (more than the plant file's 30, so a queue can form)
