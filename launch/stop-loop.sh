#!/usr/bin/env bash
# Starts and stops the default plant (mhm_launch launch/plant.yaml) again and
# again and counts, per stop, the processes that did not end with exit code 0
# (the launcher names each: "player/0 stopped (killed by signal 6 (Aborted))").
#   launch/stop-loop.sh [STOPS] [DOMAIN]      (defaults: 30 stops, domain 228)
#   MHM_BUILD_DIR  where bin/ is (default build)
#   MHM_UP_S       how long each plant runs once in service (default 2 s)
# Prints one line per stop and a total; exits 1 when any process ended
# unclean or a plant never came into service. Run it under the lock of the
# plant tests (flock /tmp/mhm-dds.lock launch/stop-loop.sh).
set -uo pipefail
cd "$(dirname "$0")/.."
stops=${1:-30}
domain=${2:-228}
bin=${MHM_BUILD_DIR:-build}/bin
up_s=${MHM_UP_S:-2}
scratch=$(mktemp -d /tmp/mhm-stop-loop.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
unclean_total=0
not_up=0
for i in $(seq 1 "$stops"); do
  log=$scratch/launch_$i.log
  "$bin/mhm_launch" launch/plant.yaml --bin-dir "$bin" --domain "$domain" --time-scale 50 >"$log" 2>&1 &
  pid=$!
  up=no
  for _ in $(seq 1 60); do
    if "$bin/mhmctl" --domain "$domain" status 2>/dev/null | grep -q "out of service: none"; then
      up=yes
      break
    fi
    sleep 0.5
  done
  [ "$up" = yes ] || not_up=$((not_up + 1))
  sleep "$up_s"
  if ! kill -TERM "$pid" 2>/dev/null; then
    echo "stop $i: the launcher had ended before its stop:"
    tail -5 "$log"
  fi
  wait "$pid"
  code=$?
  unclean=$(grep -c -e " stopped (" -e " ended (" "$log")
  unclean_total=$((unclean_total + unclean))
  echo "stop $i: launcher exit $code, in service: $up, unclean exits: $unclean $(grep -e " stopped (" -e " ended (" "$log" | sed 's/.*| //' | tr '\n' ';')"
  [ "$unclean" -eq 0 ] || cp "$log" "/tmp/mhm-stop-loop-unclean-$domain-$i.log"
done
echo "$stops stops, $unclean_total unclean process exits, $not_up plants not in service"
[ "$unclean_total" -eq 0 ] && [ "$not_up" -eq 0 ]
