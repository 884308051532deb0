#!/bin/sh
# Housekeeper on against off: the plant file as it is, and a copy with
# housekeeper.enabled set to false; spt, kiosk and library, 5 seeds.
# Usage: sim/scripts/housekeeper_sweep.sh [OUT] [HOURS]   (from the source root, mhm_sim built)
set -eu
out=${1:-out/housekeeper}
hours=${2:-6}
sim=${MHM_SIM:-build/bin/mhm_sim}
mkdir -p "$out"
sed '/^housekeeper:/,/^$/ s/^\(  enabled:\) true/\1 false/' launch/plant.yaml > "$out/plant_off.yaml"
grep -q '^  enabled: false' "$out/plant_off.yaml" || { echo "housekeeper.enabled not found in launch/plant.yaml" >&2; exit 1; }
run() {  # workload rates
  for mode in on off; do
    config=launch/plant.yaml
    [ "$mode" = off ] && config="$out/plant_off.yaml"
    "$sim" sweep --config "$config" --workload "sim/workloads/$1.yaml" --policies spt --rates "$2" --seeds 5 --threads 1 \
      --hours "$hours" --no-plot --out "$out/$1/$mode"
  done
  python3 sim/scripts/tables.py housekeeper "$out/$1/on" "$out/$1/off" > "$out/$1.md"
}
run kiosk "${MHM_KIOSK_RATES:-2,5,10,20,30}"
run library "${MHM_LIBRARY_RATES:-0.1,0.3,0.5}"
cat "$out/kiosk.md" "$out/library.md"
