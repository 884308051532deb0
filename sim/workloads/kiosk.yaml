# kiosk: a record shop's listening counter. Customers hear short previews of
# a disc (10-20 s), so each request is mostly gripper work (fetch + return,
# about 10 s per request in a column) and the five grippers saturate long
# before the 15 players do: the regime of the paper's Fig. 2.
# docs/WORKLOADS.md explains every key.
name: kiosk
description: short previews at a shop counter; the grippers are the bottleneck
rate_per_min: 20            # Poisson arrivals; mhm_sim --rate overrides it
popularity:
  zipf_exponent: 0.8        # popularity of the rank-r disc ~ 1 / r^0.8
  drift_period_h: 2.0       # every 2 h this week's favourites change ...
  drift_ranks: 25           # ... the ranking rotates by 25 places
listening:                  # how long a customer listens
  distribution: uniform
  min_s: 10.0
  max_s: 20.0
patience:                   # how long a customer waits before walking away
  distribution: lognormal   # few leave in the first minute, some stay for ten
  mean_s: 240.0
  sigma: 0.6
priorities:                 # priority factor (lower is served sooner) and share of users
  - {factor: 1.0, share: 0.9}
  - {factor: 0.5, share: 0.1}   # staff demonstrating a disc
over_requesting:
  share: 0.02               # 2 % of the requests come from ...
  users: 3                  # ... three customers who keep pressing the button
population: 400             # regular customers: a visit is by one of them who is not already at the counter
resample_busy_discs: true   # the kiosk greys out discs in use; the customer picks another
posts: 200                  # headphones along the counter (the plant file's 30 would cap the queue)
