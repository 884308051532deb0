#!/usr/bin/env bash
# mhm_chaos: the default plant on the bed of hosts (netbed.sh, no multicast,
# unicast peers) under load, with random agent kills, manager kills and
# board link cuts for a bounded time. Every process is started by this
# script, each agent with its own state file and the manager on its store,
# so a killed one is started again as a board's supervisor would. At the
# end every link is back: it waits for every agent in service, and reports
# what it did and what was lost: the load generator's requests not answered
# or failed, and the audit's differences. Exit 0 when nothing was lost.
#   mhm_chaos.sh BUILD_DIR SOURCE_DIR [--duration S] [--seed N] [--domain D]
# Needs root (exit 77 otherwise).
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
shift 2
duration=60
seed=$$
domain=67
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    *) echo "mhm_chaos: unknown option $1 (--duration S, --seed N, --domain D)" >&2; exit 2 ;;
  esac
done
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=netbed.sh
source "$here/netbed.sh"
bed_require_root
# shellcheck source=bed_plant.sh
source "$here/bed_plant.sh"

scale=${MHM_BED_TIME_SCALE:-50}
plant=$src/launch/plant.yaml
mode=peer
logs=$(mktemp -d /tmp/mhm-chaos-XXXXXX)
mkdir -p "$logs/state"
say() { echo "mhm_chaos: $*"; }
fail() {
  say "FAILED: $*"
  for f in "$logs"/*.log; do echo "--- $f (last 15 lines)"; tail -15 "$f"; done
  exit 1
}
RANDOM=$seed
bed_init "c$domain"
bed_plant_hosts

# name -> "host binary args"; pid per name.
declare -A where pid
add_agent() { where[$1]="$2 $3 ${4:-}"; }
for c in 0 1 2 3 4; do add_agent "linear_element/$c" a mhm_linear_element "--id $c"; done
add_agent carousel a mhm_carousel
for p in $(seq 0 14); do add_agent "player/$p" b mhm_player "--id $p"; done
add_agent switching_matrix b mhm_switching_matrix
agents=("${!where[@]}")

start_agent() {
  local name=$1 host bin args
  read -r host bin args <<<"${where[$name]}"
  # shellcheck disable=SC2046,SC2086
  bed_start "$host" "$logs/$host.log" "$build/bin/$bin" $args --config "$plant" --domain "$domain" \
    --time-scale "$scale" --state-file "$logs/state/${name//\//_}.state" $(discovery "$host")
  pid[$name]=$BED_LAST_PID
}
start_manager() {
  # shellcheck disable=SC2046
  bed_start mgr "$logs/mgr.log" "$build/bin/mhm_manager" --config "$plant" --domain "$domain" --time-scale "$scale" \
    --db "$logs/mhm.db" $(discovery mgr)
  pid[manager]=$BED_LAST_PID
}

start_manager
for a in "${agents[@]}"; do start_agent "$a"; done
wait_status '"out_of_service":\[\]' 90 || fail "not every agent in service after the start: $(status_json)"
say "plant up on 3 hosts (seed $seed, $duration s of chaos, time scale $scale)"
start_load chaos $((duration + 20))
done_list=()
note() {
  done_list+=("$1")
  say "$1"
}
end=$(($(date +%s) + duration))
while [ "$(date +%s)" -lt "$end" ]; do
  sleep $((3 + RANDOM % 4))
  case $((RANDOM % 3)) in
    0)
      a=${agents[$((RANDOM % ${#agents[@]}))]}
      kill -KILL "${pid[$a]}" 2>/dev/null || true
      wait "${pid[$a]}" 2>/dev/null || true
      sleep 1
      start_agent "$a"
      note "killed $a (SIGKILL), started it again 1 s later"
      ;;
    1)
      kill -KILL "${pid[manager]}" 2>/dev/null || true
      wait "${pid[manager]}" 2>/dev/null || true
      sleep 2
      start_manager
      note "killed the manager (SIGKILL), started it again on its store 2 s later"
      ;;
    2)
      board=$([ $((RANDOM % 2)) -eq 0 ] && echo a || echo b)
      dirs=(both in out)
      dir=${dirs[$((RANDOM % 3))]}
      secs=$((2 + RANDOM % 14))
      bed_cut "$board" "$dir"
      sleep "$secs"
      bed_heal "$board" "$dir"
      note "cut board $board's link ($dir) for $secs s"
      ;;
  esac
done
say "chaos over; waiting for every agent in service"
wait_status '"out_of_service":\[\]' 60 || fail "not every agent back 60 s after the chaos: $(status_json)"
lost=0
wait "$load_pid" || true
summary=$(grep -a '^{' "$logs/load-chaos.log" | tail -1)
say "load: $summary"
echo "$summary" | python3 -c '
import json, sys
s = json.load(sys.stdin)
answered = s["accepted"] + s["rejected"] + s["no_free_post"]
print("mhm_chaos: %d requests, %d accepted, %d served, %d unanswered, %d failed" % (
    s["requests"], s["accepted"], s["served"], s["requests"] - answered, s["failed"]))
sys.exit(0 if s["failed"] == 0 and answered == s["requests"] else 1)' || lost=1
audit=$(CTL_TIMEOUT=30 ctl audit) || audit="no answer: $audit"
say "audit: $audit"
echo "$audit" | grep -q "no differences" || lost=1
say "did ${#done_list[@]} things:"
for d in "${done_list[@]}"; do echo "  $d"; done
[ "$lost" -eq 0 ] || fail "something was lost (above)"
say "nothing lost"
