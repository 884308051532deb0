#!/usr/bin/env bash
# The plant under docker-compose: build the image from this build's binaries,
# bring the plant up on a private network (UDP only), serve a play with
# mhmctl from another container, check the dashboard answers on its published
# port, take the plant down and up again and find the disc where it was (the
# named volumes), stop one agent container and check that the manager
# notices, tear everything down with its volumes. Exit 77 (skipped) without a
# Docker engine.
# Usage: compose_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
if ! docker info >/dev/null 2>&1 || ! command -v docker-compose >/dev/null; then
  echo "compose_test: no Docker engine or docker-compose: skipped"
  exit 77
fi
export COMPOSE_PROJECT_NAME="mhmct$$"
export MHM_IMAGE="mhm:ctest$$"
export MHM_TIME_SCALE=50
MHM_DASHBOARD_PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export MHM_DASHBOARD_PORT
compose() { docker-compose -f "$src/docker-compose.yml" "$@"; }
ctl() { compose run --rm -T ctl "$@" 2>/dev/null; }
cleanup() {
  compose down -v -t 2 --remove-orphans >/dev/null 2>&1 || true
  docker rmi "$MHM_IMAGE" >/dev/null 2>&1 || true
}
trap cleanup EXIT
fail() { echo "compose_test: FAILED: $*"; compose logs --tail=20 manager || true; exit 1; }
# Polls `ctl status --json` until it matches the pattern, for up to $2 seconds.
wait_status() {
  local pattern=$1 deadline=$(( $(date +%s) + $2 ))
  while [ "$(date +%s)" -lt "$deadline" ]; do
    if ctl status --json | grep -q -- "$pattern"; then return 0; fi
    sleep 1
  done
  return 1
}

"$src/docker/build-image.sh" "$build" "$MHM_IMAGE"
t0=$(date +%s%N)
compose up -d --scale loadgen=0 >/dev/null 2>&1 || fail "docker-compose up"
wait_status '"out_of_service":\[\]' 60 || fail "the manager never saw every agent alive"
echo "compose_test: plant up, every agent in service after $(( ($(date +%s%N) - t0) / 1000000 )) ms"

out=$(ctl play --user compose --post 2 --disc 7 --wait 60) || fail "play: $out"
echo "$out"
echo "$out" | grep -q "playing on player" || fail "the play was not served: $out"

state=$(curl -s --max-time 5 "http://127.0.0.1:$MHM_DASHBOARD_PORT/api/state") || fail "no dashboard on port $MHM_DASHBOARD_PORT"
echo "$state" | grep -q '"user":"compose"' || fail "the dashboard does not show the play: $state"
echo "compose_test: the dashboard on 127.0.0.1:$MHM_DASHBOARD_PORT shows the play"

# Down and up: the store and the devices' records are in named volumes.
before=$(ctl where --disc 7) || fail "where: $before"
compose down -t 2 >/dev/null 2>&1 || fail "docker-compose down"
compose up -d --scale loadgen=0 >/dev/null 2>&1 || fail "docker-compose up again"
wait_status '"out_of_service":\[\]' 60 || fail "after down and up the manager never saw every agent alive"
after=$(ctl where --disc 7) || fail "where after down and up: $after"
[ "$before" = "$after" ] || fail "disc 7 moved across down and up: '$before', then '$after'"
echo "compose_test: after down and up, disc 7 is where it was: $after"
ctl stop --user compose || fail "stop"

t1=$(date +%s%N)
compose stop -t 1 player_5 >/dev/null 2>&1
wait_status '"out_of_service":\[[^]]*"player/5"' 20 || fail "the manager did not notice player/5 stopped"
noticed=$(compose logs --no-color manager | grep "player/5 out of service" | tail -1 | sed -E 's/.*\[([0-9-]+ [0-9:.]+)\].*/\1/' | head -c 23)
if [ -n "$noticed" ]; then
  echo "compose_test: the manager logged player/5 out of service $(( $(date -u -d "$noticed" +%s%N) / 1000000 - t1 / 1000000 )) ms after docker stop began"
fi
echo "compose_test: passed"
