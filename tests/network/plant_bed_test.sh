#!/usr/bin/env bash
# The default plant on a bed of three hosts without multicast (netbed.sh):
# the manager on `mgr` (10.213.0.1), the five linear elements and the
# carousel on board `a` (.2), the fifteen players and the switching matrix
# on board `b` (.3). Each host runs its share with `mhm_launch --only`.
#   plant_bed_test.sh BUILD_DIR SOURCE_DIR DOMAIN MODE PHASE...
# MODE: peer (every process --peer the other hosts; its own host it adds by
# itself) or server (a Discovery Server on mgr, started by mhm_launch
# --start-discovery-server; every process --discovery-server 10.213.0.1:11811).
# Phases, in order, each on the running plant:
#   serve   a play served; the time from launch to every agent in service and
#           to the first play, and the dispatch latency p50/p99 after a load
#   cut3 / cut30   board b's link cut both ways for 3 s / 30 s under load:
#           its agents out of service (manager's log, with the reason) and
#           back after the link's return; the times are printed, and bounded
#           at 3 s and 4 s ($MHM_BED_OUT_MS, $MHM_BED_BACK_MS) for a loaded host
#   loss    5 % loss each way on board a's link under load: plays served,
#           the latency measured
#   oneway-out / oneway-in   board a not heard by the others / board a
#           hearing nobody, for 15 s (past the 10 s participant lease) under
#           load: every agent back in service after the link's return, without
#           a restart (the time printed, bounded at $MHM_BED_BACK_MS)
#   lossless  no request of the loads so far ended failed (a request on a
#           column cut off waits for it, or is refused while it is out)
#   audit   the audit clean: the manager's disc database equals the agents'
#           truth (listed last, after the phases it judges)
# Exit 77 (skipped) when not root.
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
domain=$3
mode=$4
shift 4
phases=("$@")
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=netbed.sh
source "$here/netbed.sh"
bed_require_root

scale=${MHM_BED_TIME_SCALE:-50}
plant=$src/launch/plant.yaml
logs=$(mktemp -d /tmp/mhm-bed-XXXXXX)
# shellcheck source=bed_plant.sh
source "$here/bed_plant.sh"
bed_init "n$domain"
bed_plant_hosts
say() { echo "plant_bed[$mode]: $*"; }
fail() {
  say "FAILED: $*"
  for f in "$logs"/*.log; do echo "--- $f (last 25 lines)"; tail -25 "$f"; done
  exit 1
}
now_ms() { echo $(($(date +%s%N) / 1000000)); }

board_b_agents='"player/[0-9]*"'
cut_both() {
  local secs=$1 cut healed out back
  start_load "cut$secs" $((secs + 25))
  sleep 5
  cut=$(now_ms)
  bed_cut b both
  sleep "$secs"
  healed=$(now_ms)
  bed_heal b both
  sleep 6
  finish_load "cut$secs"
  out=$(log_time_after "player/3 out of service" "$cut")
  back=$(log_time_after "player/3 back in service" "$healed")
  [ -n "$out" ] || fail "cut $secs s: the manager never took player/3 out of service"
  [ -n "$back" ] || fail "cut $secs s: player/3 never came back"
  grep -a "player/3 out of service" "$logs/mgr.log" | tail -1 | sed 's/^/  /'
  say "cut both ways $secs s: player/3 out after $((out - cut)) ms, back $((back - healed)) ms after the link returned"
  # Bounds with room for a loaded host (the figures are measured, not the test).
  [ $((out - cut)) -le "${MHM_BED_OUT_MS:-3000}" ] || fail "cut $secs s: out of service after $((out - cut)) ms"
  # Past the participant lease every agent joins again as a new participant
  # (wire::LinkWatch), which costs a rediscovery: a longer bound.
  local bound=${MHM_BED_BACK_MS:-4000}
  [ "$secs" -lt 10 ] || bound=${MHM_BED_BACK_LONG_MS:-8000}
  [ $((back - healed)) -le "$bound" ] || fail "cut $secs s: back after $((back - healed)) ms"
  wait_status '"out_of_service":\[\]' 10 || fail "cut $secs s: not every agent is back: $(status_json)"
}

board_a_agents="linear_element/0 linear_element/1 linear_element/2 linear_element/3 linear_element/4 carousel"
one_way() {
  local dir=$1 cut healed agent back out last=0
  start_load "oneway-$dir" 40
  sleep 3
  cut=$(now_ms)
  bed_cut a "$dir"
  sleep 15
  bed_heal a "$dir"
  healed=$(now_ms)
  wait_status '"out_of_service":\[\]' 20 || fail "one way ($dir): not every agent back 20 s after the link returned: $(status_json)"
  finish_load "oneway-$dir"
  grep -a "joining again" "$logs/a.log" | sed -E 's/[0-9]+ ms/N ms/; s/[0-9a-f.]{20,}/P/' | sort | uniq -c | sed 's/^/  /' || true
  # Detected: the manager took board a's agents out (it cannot hear them, or
  # their links with it are gone).
  out=$(log_time_after "linear_element/0 out of service" "$cut")
  [ -n "$out" ] || fail "one way ($dir): the manager never took linear_element/0 out of service"
  say "one way ($dir) 15 s: linear_element/0 out of service $((out - cut)) ms after the cut"
  # Each of board a's agents: its first return to service after the link's.
  for agent in $board_a_agents; do
    back=$(log_time_after "$agent back in service" "$cut")
    [ -n "$back" ] || continue  # never taken out (the cut was too short for it)
    [ "$back" -ge "$healed" ] || continue
    [ "$back" -le "$last" ] || last=$back
  done
  if [ "$last" -gt 0 ]; then
    say "one way ($dir) 15 s: every agent of board a back in service $((last - healed)) ms after the link returned"
    [ $((last - healed)) -le "${MHM_BED_BACK_MS:-4000}" ] || fail "one way ($dir): back after $((last - healed)) ms"
  else
    say "one way ($dir) 15 s: board a's agents were back before the link returned"
  fi
}

t0=$(now_ms)
if [ "$mode" = server ]; then
  launch mgr --only manager --start-discovery-server
else
  launch mgr --only manager
fi
launch a --no-manager --only linear_element --only carousel
launch b --no-manager --only player --only switching_matrix
wait_status '"out_of_service":\[\]' 60 || fail "not every agent in service 60 s after the launch: $(status_json)"
t_service=$(now_ms)
grep -a -m1 "discovery" "$logs/a.log" | sed 's/^/  /' || true
out=$(CTL_TIMEOUT=30 ctl play --user bed --post 2 --disc 7 --wait 60) || fail "play: $out"
echo "$out" | grep -q "playing on player" || fail "the play was not served: $out"
t_play=$(now_ms)
ctl stop --user bed >/dev/null || fail "stop"
say "every agent in service $((t_service - t0)) ms after the launch, first play served at $((t_play - t0)) ms"

for phase in "${phases[@]}"; do
  case "$phase" in
    serve)
      start_load serve 20
      finish_load serve
      say "dispatch latency ($mode discovery, time scale $scale): $(latency)"
      ;;
    cut3) cut_both 3 ;;
    cut30) cut_both 30 ;;
    loss)
      start_load loss 30
      bed_loss a 0.05
      sleep 30
      bed_loss_off a 0.05
      finish_load loss
      say "5 % loss on board a's link: $(latency)"
      ;;
    oneway-out) one_way out ;;
    oneway-in) one_way in ;;
    lossless)
      python3 -c '
import json, sys
failed = []
for line in open(sys.argv[1]):
    name, summary = line.split(" ", 1)
    if json.loads(summary)["failed"]:
        failed.append((name, json.loads(summary)["failed"]))
sys.exit("requests failed: %s" % failed if failed else 0)' "$logs/summaries" || fail "requests lost: $(cat "$logs/summaries")"
      say "nothing lost: no request failed"
      ;;
    audit)
      audit=$(CTL_TIMEOUT=30 ctl audit) || fail "audit: $audit"
      echo "$audit" | grep -q "no differences" || fail "audit not clean: $audit"
      say "audit clean"
      ;;
    *) fail "unknown phase $phase" ;;
  esac
done
say "passed"
