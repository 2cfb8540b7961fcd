#!/usr/bin/env bash
# Runs each libFuzzer harness of the readers for SECONDS (default 30) on its seed corpus
# (fuzz/corpus/NAME, kept in the repository; new inputs go to build/fuzz/corpus/NAME).
# Builds the fuzz preset first unless --no-build. Prints the executions and crashes per harness
# and exits non-zero if any harness crashed; crashing inputs are kept in build/fuzz/artifacts/.
#   scripts/fuzz.sh [--no-build] [SECONDS] [HARNESS ...]   (HARNESS: recording joint_centres
#   scene weights limits stream; default all)
set -euo pipefail
cd "$(dirname "$0")/.."
build=1
if [ "${1:-}" = "--no-build" ]; then build=0; shift; fi
seconds=${1:-30}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(recording joint_centres scene weights limits stream)
if [ $build -eq 1 ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
fi
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
failed=0
for name in "${harnesses[@]}"; do
  bin=build/fuzz/fuzz/${name}_fuzzer
  work=build/fuzz/corpus/$name
  artifacts=build/fuzz/artifacts/$name
  rm -rf "$artifacts"
  mkdir -p "$work" "$artifacts"
  log=build/fuzz/$name.log
  status=0
  "$bin" "$work" "fuzz/corpus/$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(find "$artifacts" -type f | wc -l)
  echo "fuzz $name: ${runs:-?} executions in ${seconds} s, $crashes crash(es)$([ $status -ne 0 ] && echo ", exit $status, see $log")"
  if [ $status -ne 0 ] || [ "$crashes" -ne 0 ]; then
    failed=1
    grep -m5 -E 'ERROR|SUMMARY|invariant|terminate' "$log" >&2 || true
  fi
done
exit $failed
