#!/bin/sh
# Hints against --no-hints on the same traces: kiosk_hints (half of the
# requests hinted about 20 s ahead, 80 % accurate), the default policy,
# light load to overload, 5 seeds, one run at a time (a shared machine).
# Usage: sim/scripts/hints_sweep.sh [OUT] [HOURS]   (from the source root, mhm_sim built)
set -eu
out=${1:-out/hints}
hours=${2:-6}
sim=${MHM_SIM:-build/bin/mhm_sim}
rates=${MHM_RATES:-2,5,10,15,20,25}
for mode in hints none; do
  flag=
  [ "$mode" = none ] && flag=--no-hints
  "$sim" sweep --config launch/plant.yaml --workload sim/workloads/kiosk_hints.yaml --policies spt_aging \
    --rates "$rates" --seeds 5 --hours "$hours" --threads 1 --no-plot $flag --out "$out/$mode"
done
python3 sim/scripts/tables.py hints "$out/hints" "$out/none" | tee "$out/hints.md"
