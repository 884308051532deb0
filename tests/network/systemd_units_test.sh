#!/usr/bin/env bash
# deploy/*.service pass `systemd-analyze verify`, with their binaries taken
# from this build (the units name /usr/local/bin, where DEPLOY.md installs
# them), and mhm-agent maps every agent name of the default plant to its
# binary and refuses a wrong one. Exit 77 (skipped) without systemd-analyze
# or where it cannot run.
# Usage: systemd_units_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
if ! command -v systemd-analyze >/dev/null; then
  echo "systemd_units_test: skipped: no systemd-analyze (Debian package systemd, .ci/setup)"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "systemd_units_test: FAILED: $*"; exit 1; }
mkdir -p "$dir/etc"
sed -e "s|/etc/mhm/plant.yaml|$src/launch/plant.yaml|" "$src/deploy/mhm.env" >"$dir/etc/mhm.env"
for unit in "$src"/deploy/*.service; do
  sed -e "s|/usr/local/bin|$build/bin|g" -e "s|/usr/local/lib/mhm|$src/deploy|g" \
    -e "s|/etc/mhm/mhm.env|$dir/etc/mhm.env|g" "$unit" >"$dir/$(basename "$unit")"
done
# The discovery server's binary may be missing (fastdds-tools): point it at true.
command -v fast-discovery-server >/dev/null || sed -i "s|/usr/bin/fast-discovery-server|$(command -v true)|" "$dir/mhm-discovery-server.service"
cp "$dir/mhm-agent@.service" "$dir/mhm-agent@linear_element-0.service"
if ! out=$(cd "$dir" && systemd-analyze verify --man=no ./mhm-agent@linear_element-0.service ./mhm-manager.service \
  ./mhm-discovery-server.service 2>&1); then
  if echo "$out" | grep -qi "failed to initialize manager\|No such file or directory.*/run/systemd\|Operation not permitted"; then
    echo "systemd_units_test: skipped: systemd-analyze cannot run here: $out"
    exit 77
  fi
  fail "systemd-analyze verify: $out"
fi
[ -z "$out" ] || fail "systemd-analyze verify warned: $out"
echo "systemd_units_test: the units verify"

# mhm-agent: every agent of the default plant has a binary; a bad name is refused.
agents="carousel switching_matrix $(seq -f 'linear_element-%g' 0 4) $(seq -f 'player-%g' 0 14)"
for a in $agents; do
  kind=${a%%-*}
  [ -x "$build/bin/mhm_$kind" ] || fail "mhm-agent $a: no $build/bin/mhm_$kind"
done
if out=$("$src/deploy/mhm-agent" gripper-2 2>&1); then fail "mhm-agent gripper-2 started"; fi
echo "$out" | grep -q "no agent name" || fail "mhm-agent gripper-2 said: $out"
# The wrapper execs the agent's binary (--help: no DDS participant is made).
out=$(MHM_BIN_DIR=$build/bin MHM_CONFIG=$src/launch/plant.yaml MHM_STATE_DIR=$dir MHM_AGENT_FLAGS=--help \
  "$src/deploy/mhm-agent" player-3 2>&1) || fail "mhm-agent player-3: $out"
echo "$out" | grep -q "mhm agent player/0" || fail "mhm-agent player-3 ran something else: $out"
echo "systemd_units_test: passed"
