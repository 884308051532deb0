#!/usr/bin/env bash
# The simulator's behaviour pinned: a fixed set of `mhm_sim run`s must print
# the same JSON, byte for byte, as tests/sim/golden/runs.json (the run's
# wall_s aside, the one figure that depends on the machine). A refactoring of
# the core keeps this file as it is; a change meant to alter behaviour
# regenerates it in the same commit and says why:
#   tests/sim/golden_test.sh build/bin/mhm_sim --update
# Runs: kiosk and library; fifo, spt and spt_aging; light load and overload;
# the plant file's housekeeper (on); seeds 1 and 2; 3 simulated hours each.
set -euo pipefail
sim=${1:?usage: golden_test.sh MHM_SIM [--update]}
mode=${2:-check}
root=$(cd "$(dirname "$0")/../.." && pwd)
golden=$root/tests/sim/golden/runs.json
hours=3
# workload, light rate, overload rate (arrivals per minute)
cases=("kiosk 10 60" "library 0.3 3")
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for c in "${cases[@]}"; do
  read -r workload light heavy <<<"$c"
  for policy in fifo spt spt_aging; do
    for rate in "$light" "$heavy"; do
      for seed in 1 2; do
        echo "# $workload $policy rate $rate seed $seed" >>"$out"
        "$sim" run --config "$root/launch/plant.yaml" --workload "$root/sim/workloads/$workload.yaml" \
          --policy "$policy" --rate "$rate" --hours "$hours" --seed "$seed" --json |
          grep -v '"wall_s":' >>"$out"
      done
    done
  done
done
if [ "$mode" = "--update" ]; then
  cp "$out" "$golden"
  echo "golden_test: wrote $golden"
  exit 0
fi
if ! diff -u "$golden" "$out"; then
  echo "golden_test: the simulator's output differs from $golden (see the diff above)" >&2
  exit 1
fi
echo "golden_test: $(grep -c '^#' "$golden") runs identical"
