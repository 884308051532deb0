#!/usr/bin/env bash
# How the secured default plant starts, launch after launch (docs/RESULTS.md,
# "Security"):
#
#   flock /tmp/mhm-dds.lock bench/security_start.sh [RUNS] [DOMAIN] [secured|unsecured]
#
# Each run: mhm_launch launch/plant.yaml --time-scale 50 (all 24 processes at
# once), the time to the manager's "every agent in service" (at most 150 s),
# then an mhmctl play (--wait 60) and its time, the processes that joined
# again (and why), or the link still missing at 150 s. MHM_BIN_DIR names
# another build's bin directory.
set -uo pipefail
cd "$(dirname "$0")/.."
runs=${1:-20} domain=${2:-231} mode=${3:-secured}
bin=${MHM_BIN_DIR:-build/bin}
work=$(mktemp -d /tmp/mhm_security_start.XXXX)
trap 'rm -rf "$work"' EXIT
sec=()
if [ "$mode" = secured ]; then
  bash launch/make-pki.sh launch/plant.yaml "$work/pki" --bin-dir "$bin" >/dev/null
  sec=(--security "$work/pki")
fi
ok=0
for i in $(seq 1 "$runs"); do
  log="$work/run-$i.log"
  t0=$(date +%s.%N)
  "$bin/mhm_launch" launch/plant.yaml --domain "$domain" --time-scale 50 "${sec[@]}" > "$log" 2>&1 &
  launcher=$!
  up=""
  deadline=$((SECONDS + 150))
  while [ $SECONDS -lt $deadline ]; do
    if grep -q "every agent in service" "$log"; then up=$(echo "$(date +%s.%N) - $t0" | bc); break; fi
    sleep 0.1
  done
  played=""
  if [ -n "$up" ]; then
    t1=$(date +%s.%N)
    "$bin/mhmctl" --domain "$domain" "${sec[@]}" --timeout 30 play --user "u$i" --post 3 --disc $((100 + i)) \
      --wait 60 > "$work/ctl-$i.txt" 2>&1 && played=$(echo "$(date +%s.%N) - $t1" | bc) && ok=$((ok + 1))
  fi
  [ -n "$played" ] || [ -z "$up" ] || echo "run $i: the play: $(tr '\n' ' ' < "$work/ctl-$i.txt")"
  rejoined=$(grep "joining again" "$log" | sed 's/ *|.*: joining again.*//' | sort -u | tr '\n' ' ')
  missing=$(grep "alive but not in service" "$log" | tail -1 | sed 's/.*warning\] //')
  echo "run $i: in service ${up:-never} s, play ${played:-failed} s, joined again: ${rejoined:-none}${up:+}${up:-, missing: $missing}"
  kill -TERM $launcher
  wait $launcher
  sleep 2
done
echo "$mode: $ok of $runs launches in service and serving"
