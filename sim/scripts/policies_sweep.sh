#!/bin/sh
# fifo, spt and spt_aging on the kiosk and the library, light load to
# overload, 5 seeds, one run at a time (a shared machine); the tables of
# docs/RESULTS.md, "The policy that wins".
# Usage: sim/scripts/policies_sweep.sh [OUT] [HOURS]   (from the source root, mhm_sim built)
set -eu
out=${1:-out/policies}
hours=${2:-3}
sim=${MHM_SIM:-build/bin/mhm_sim}
run() {  # workload rates
  "$sim" sweep --config launch/plant.yaml --workload "sim/workloads/$1.yaml" --policies fifo,spt,spt_aging \
    --rates "$2" --seeds 5 --hours "$hours" --threads 1 --no-plot --out "$out/$1"
  python3 sim/scripts/tables.py policies "$out/$1" "$hours" > "$out/$1.md"
}
run kiosk "${MHM_KIOSK_RATES:-5,10,15,20,30}"
run library "${MHM_LIBRARY_RATES:-0.1,0.3,0.5}"
cat "$out/kiosk.md" "$out/library.md"
