# The plant on the bed (netbed.sh), for the network tests and mhm_chaos:
# the manager host `mgr` (10.213.0.1) and boards `a` (.2) and `b` (.3);
# mhmctl and the load generator run on mgr. The sourcing script sets
# build, plant, domain, scale, mode (peer|server), logs, and say/fail.

bed_plant_hosts() {
  bed_host mgr 10.213.0.1
  bed_host a 10.213.0.2
  bed_host b 10.213.0.3
}

discovery() {
  local host=$1 other
  if [ "$mode" = server ]; then
    echo "--discovery-server 10.213.0.1:11811"
  else
    for other in mgr a b; do [ "$other" = "$host" ] || echo "--peer $(bed_ip "$other")"; done
  fi
}
launch() {
  local host=$1
  shift
  # shellcheck disable=SC2046
  bed_start "$host" "$logs/$host.log" "$build/bin/mhm_launch" "$plant" --domain "$domain" --time-scale "$scale" \
    $(discovery "$host") ${MHM_BED_VERBOSE:+--verbose} "$@"
}
ctl() {
  # shellcheck disable=SC2046
  bed_in mgr "$build/bin/mhmctl" --domain "$domain" $(discovery mgr) --timeout "${CTL_TIMEOUT:-5}" "$@" 2>/dev/null
}
status_json() { ctl status --json; }
# Polls the status until its out_of_service list matches (jq-free: the JSON
# is one line), for up to $2 seconds.
wait_status() {
  local pattern=$1 deadline=$(($(date +%s) + $2))
  while [ "$(date +%s)" -lt "$deadline" ]; do
    if status_json | grep -q -- "$pattern"; then return 0; fi
    sleep 0.5
  done
  return 1
}
latency() {
  local s
  s=$(status_json) || return 1
  echo "$s" | python3 -c '
import json, sys
s = json.load(sys.stdin)
r, p = s["request_to_command"], s["report_to_command"]
print("request->command p50 %.1f p99 %.1f ms (%d), report->command p50 %.1f p99 %.1f ms (%d)" % (
    r["p50_us"] / 1e3, r["p99_us"] / 1e3, r["samples"], p["p50_us"] / 1e3, p["p99_us"] / 1e3, p["samples"]))'
}

# The manager's log: the time (ms) of its first line matching $1 after $2 (ms).
log_time_after() {
  local pattern=$1 after=$2
  grep -a -- "$pattern" "$logs/mgr.log" | sed -nE 's/.*\[([0-9]{4}-[0-9-]+ [0-9:.]+)\].*/\1/p' | while read -r d t; do
    local ms=$(($(date -u -d "$d $t" +%s%N) / 1000000))
    if [ "$ms" -ge "$after" ]; then
      echo "$ms"
      break
    fi
  done
}

load_pid=""
start_load() {
  # shellcheck disable=SC2046
  bed_start mgr "$logs/load-$1.log" "$build/bin/mhm_loadgen" --config "$plant" --domain "$domain" \
    --time-scale "$scale" $(discovery mgr) --rate "${MHM_BED_RATE:-10}" --duration "$2" --seed "$domain" --json
  load_pid=$BED_LAST_PID
}
finish_load() {
  local summary
  wait "$load_pid" || fail "the load generator of $1 ended with $?"
  summary=$(grep -a '^{' "$logs/load-$1.log" | tail -1)
  say "$1: load $summary"
  echo "$1 $summary" >>"$logs/summaries"
  echo "$summary" | python3 -c '
import json, sys
s = json.load(sys.stdin)
answered = s["accepted"] + s["rejected"] + s["no_free_post"]
# A request on a column whose board was cut ends failed, with the reason
# the manager gives (a withdrawal); none may go unanswered.
ok = answered == s["requests"] and s["served"] > 0
sys.exit(0 if ok else 1)' || fail "$1: requests unanswered or none served: $summary"
}

