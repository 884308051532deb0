#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a bounded time.
#   bash fuzz/run.sh [SECONDS_PER_TARGET]   (default 20)
# New inputs go to a temporary folder; the committed corpus is only read.
# Without clang++ it says so and succeeds (the fuzzers are an extra check).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
build=${MHM_FUZZ_BUILD_DIR:-build-fuzz}
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found, fuzzers skipped"
  exit 0
fi
cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "${MHM_JOBS:-$(nproc)}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for target in config requests; do
  mkdir -p "$work/$target"
  echo "fuzz: ${target}_fuzzer for ${seconds}s"
  if ! "$build/${target}_fuzzer" "$work/$target" "fuzz/corpus/$target" -max_total_time="$seconds" \
      -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
      -artifact_prefix="$work/" >"$work/$target.log" 2>&1; then
    status=1
    tail -40 "$work/$target.log"
    mkdir -p fuzz/crashes && cp "$work"/crash-* "$work"/leak-* "$work"/timeout-* fuzz/crashes/ 2>/dev/null || true
    echo "fuzz: ${target}_fuzzer FAILED (inputs kept in fuzz/crashes/)"
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$target.log" | sed "s/^/fuzz: $target /"
  fi
done
[ $status -eq 0 ] && echo "fuzz: 2 passed, 0 failed" || echo "fuzz: failures above"
exit $status
