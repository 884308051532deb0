# kiosk_hints: the kiosk (kiosk.yaml), where half of the customers look at a
# disc's page on the counter's screen about 20 s before pressing play. The
# screen sends each look as a hint (mhm/hint); 80 % of the hints are followed
# by a request for that disc, the others by a request for another one.
# docs/WORKLOADS.md explains every key.
name: kiosk_hints
description: the kiosk, half of the requests hinted about 20 s ahead, 80 % accurate
rate_per_min: 5
popularity:
  zipf_exponent: 0.8
  drift_period_h: 2.0
  drift_ranks: 25
listening:
  distribution: uniform
  min_s: 10.0
  max_s: 20.0
patience:
  distribution: lognormal
  mean_s: 240.0
  sigma: 0.6
priorities:
  - {factor: 1.0, share: 0.9}
  - {factor: 0.5, share: 0.1}
over_requesting:
  share: 0.02
  users: 3
population: 400
resample_busy_discs: true
posts: 200
hints:
  share: 0.5                # of the requests, preceded by a hint
  lead:                     # from the look to the press of play
    distribution: uniform
    min_s: 15.0
    max_s: 25.0
  accuracy: 0.8             # of the hints, followed by a request for the hinted disc
