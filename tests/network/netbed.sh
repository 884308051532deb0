# netbed: a bed of hosts for the network tests, sourced by them.
#
# Every host is a network namespace with one veth link (eth0) to a bridge in
# a switch namespace of its own, on the private subnet 10.213.0.0/24; the
# test's hosts reach one another and nothing else (the root namespace is not
# touched, so parallel tests, each with its own namespaces, do not meet).
# Multicast is off on every link and dropped by iptables, so discovery must
# be unicast. Faults are iptables rules on the receiving side (a cut or a
# lossy cable drops silently; the sender sees no error):
#   bed_cut HOST in|out|both     HOST stops hearing the others / is not heard
#   bed_heal HOST in|out|both
#   bed_loss HOST P              drops each datagram to or from HOST with probability P
#   bed_loss_off HOST P
# Everything made goes in bed_teardown, run on exit whatever happened:
# the processes started with bed_start, then the namespaces (their veths
# and iptables rules go with them).
#
#   source netbed.sh; bed_init TAG; bed_host mgr 10.213.0.1; ...
#   bed_start mgr LOG command...   (in the background in mgr's namespace: BED_LAST_PID)

BED_SUBNET_PREFIX=10.213.0
BED_HOSTS=()
BED_PIDS=()

bed_log() { echo "netbed[$BED]: $*"; }

# Exit 77 (ctest: skipped) when this cannot make namespaces.
bed_require_root() {
  local why=""
  if [ "$(id -u)" -ne 0 ]; then why="needs root (network namespaces, veth links, iptables)"
  elif ! command -v ip >/dev/null || ! command -v iptables >/dev/null; then why="needs iproute2 and iptables (.ci/setup)"
  elif ! ip netns add "mhmprobe$$" 2>/dev/null; then why="cannot make a network namespace here"
  else ip netns del "mhmprobe$$"
  fi
  if [ -n "$why" ]; then
    echo "network test skipped: $why"
    exit 77
  fi
}

# TAG names this test's namespaces (TAG-PID-host), so parallel tests differ.
bed_init() {
  BED="$1-$$"
  BED_SW="$BED-sw"
  trap bed_teardown EXIT
  trap 'exit 130' INT TERM
  ip netns add "$BED_SW"
  ip -n "$BED_SW" link add br0 type bridge
  ip -n "$BED_SW" link set br0 up
  ip -n "$BED_SW" link set lo up
}

bed_ns() { echo "$BED-$1"; }
bed_ip() { eval "echo \$BED_IP_$1"; }

# bed_host NAME ADDRESS: a host on the bridge, multicast off.
bed_host() {
  local name=$1 addr=$2 ns
  ns=$(bed_ns "$name")
  ip netns add "$ns"
  BED_HOSTS+=("$name")
  eval "BED_IP_$name=$addr"
  ip link add eth0 netns "$ns" type veth peer name "v$name" netns "$BED_SW"
  ip -n "$BED_SW" link set "v$name" master br0 up
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "$addr/24" dev eth0
  ip -n "$ns" link set eth0 multicast off
  ip -n "$ns" link set eth0 up
  # No multicast at all: what a network without it looks like to Fast DDS.
  for chain in INPUT OUTPUT; do
    ip netns exec "$ns" iptables -A "$chain" -d 224.0.0.0/4 -j DROP
  done
}

bed_in() {
  local name=$1
  shift
  ip netns exec "$(bed_ns "$name")" "$@"
}

# bed_start HOST LOG command...: in the background, its own process group;
# its pid in BED_LAST_PID (appends to LOG).
bed_start() {
  local name=$1 log=$2
  shift 2
  ip netns exec "$(bed_ns "$name")" setsid "$@" >>"$log" 2>&1 &
  BED_LAST_PID=$!
  BED_PIDS+=("$BED_LAST_PID")
}

# The rules of a fault on HOST's side; $2 in|out|both, $3 extra match.
bed_rules() {
  local op=$1 name=$2 dir=$3
  shift 3
  local ip other
  ip=$(bed_ip "$name")
  if [ "$dir" = in ] || [ "$dir" = both ]; then
    bed_in "$name" iptables "$op" INPUT -i eth0 "$@" -j DROP
  fi
  if [ "$dir" = out ] || [ "$dir" = both ]; then
    for other in "${BED_HOSTS[@]}"; do
      [ "$other" = "$name" ] || bed_in "$other" iptables "$op" INPUT -s "$ip" "$@" -j DROP
    done
  fi
}

bed_cut() { bed_rules -I "$1" "$2"; }
bed_heal() { bed_rules -D "$1" "$2"; }
bed_loss() { bed_rules -I "$1" both -m statistic --mode random --probability "$2"; }
bed_loss_off() { bed_rules -D "$1" both -m statistic --mode random --probability "$2"; }

# Stops what bed_start started (SIGTERM, then SIGKILL after 5 s), then
# anything else still in the namespaces, and deletes them.
bed_teardown() {
  local pid name ns deadline left
  for pid in "${BED_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  deadline=$(($(date +%s) + 5))
  for pid in "${BED_PIDS[@]}"; do
    while kill -0 "$pid" 2>/dev/null && [ "$(date +%s)" -lt "$deadline" ]; do sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  for name in "${BED_HOSTS[@]}"; do
    ns=$(bed_ns "$name")
    left=$(ip netns pids "$ns" 2>/dev/null || true)
    # shellcheck disable=SC2086
    [ -z "$left" ] || kill -KILL $left 2>/dev/null || true
  done
  wait 2>/dev/null || true
  for name in "${BED_HOSTS[@]}"; do ip netns del "$(bed_ns "$name")" 2>/dev/null || true; done
  [ -z "${BED_SW:-}" ] || ip netns del "$BED_SW" 2>/dev/null || true
}
