#!/usr/bin/env bash
# What DDS Security costs the default plant, secured against unsecured, in
# one run on one host (docs/RESULTS.md, "Security"):
#
#   flock /tmp/mhm-dds.lock bench/security_cost.sh [DOMAIN] [RUNS]
#
# MHM_BIN_DIR names another build's bin directory. For each mode, RUNS launches of launch/plant.yaml (time scale 5, a load of
# 20 requests a minute), each: the time from the launch to the manager's
# "every agent in service" (at most 120 s), then 60 s of load, then the
# manager's dispatch latency p50 / p99 (mhmctl status --json:
# request_to_command, report_to_command), the CPU seconds the 24 processes
# used in those 60 s, and their resident memory at the end.
set -uo pipefail
cd "$(dirname "$0")/.."
domain=${1:-231} runs=${2:-3}
bin=${MHM_BIN_DIR:-build/bin}
work=$(mktemp -d /tmp/mhm_security_cost.XXXX)
trap 'rm -rf "$work"' EXIT
bash launch/make-pki.sh launch/plant.yaml "$work/pki" --bin-dir "$bin" >/dev/null

pids_of() {  # the processes whose command line has --domain $domain, the launcher's children
  for p in /proc/[0-9]*; do
    if tr '\0' ' ' < "$p/cmdline" 2>/dev/null | grep -q -- "--domain $domain "; then echo "${p#/proc/}"; fi
  done
}
cpu_ticks() {  # utime + stime of the given pids
  local sum=0
  for p in "$@"; do
    [ -r "/proc/$p/stat" ] || continue
    set -- $(sed 's/^.*) //' "/proc/$p/stat")
    sum=$((sum + ${12} + ${13}))
  done
  echo $sum
}
rss_kb() { local sum=0; for p in "$@"; do sum=$((sum + $(awk '/VmRSS/ {print $2}' "/proc/$p/status" 2>/dev/null || echo 0))); done; echo $sum; }

echo "mode | run | in service after launch (s) | request->command p50/p99 (ms) | report->command p50/p99 (ms) | CPU s per 60 s (all) | manager CPU s | RSS all (MB) | RSS manager (MB)"
for mode in unsecured secured; do
  sec=()
  [ $mode = secured ] && sec=(--security "$work/pki")
  for run in $(seq 1 "$runs"); do
    log="$work/$mode-$run.log"
    t0=$(date +%s.%N)
    $bin/mhm_launch launch/plant.yaml --domain "$domain" --time-scale 5 --load 20 "${sec[@]}" > "$log" 2>&1 &
    launcher=$!
    up=never
    for _ in $(seq 1 1200); do
      if grep -q "every agent in service" "$log"; then up=$(echo "$(date +%s.%N) - $t0" | bc); break; fi
      sleep 0.1
    done
    pids=$(pids_of)
    manager=$(pgrep -f -- "mhm_manager .*--domain $domain " | head -1 || true)
    c0=$(cpu_ticks $pids); m0=$(cpu_ticks $manager)
    sleep 60
    c1=$(cpu_ticks $pids); m1=$(cpu_ticks $manager)
    hz=$(getconf CLK_TCK)
    json=$($bin/mhmctl --domain "$domain" "${sec[@]}" --timeout 30 status --json 2>/dev/null || echo '{}')
    lat() { echo "$json" | python3 -c "import json,sys; d=json.load(sys.stdin).get('$1',{}); print('%.2f / %.2f' % (d.get('p50_us',-1)/1000, d.get('p99_us',-1)/1000))" 2>/dev/null || echo "-"; }
    printf "%s | %s | %s | %s | %s | %.1f | %.1f | %.0f | %.0f\n" "$mode" "$run" "$up" "$(lat request_to_command)" \
      "$(lat report_to_command)" "$(echo "($c1 - $c0) / $hz" | bc -l)" "$(echo "($m1 - $m0) / $hz" | bc -l)" \
      "$(echo "$(rss_kb $pids) / 1024" | bc -l)" "$(echo "$(rss_kb $manager) / 1024" | bc -l)"
    kill -TERM $launcher; wait $launcher || true
    sleep 2
  done
done
