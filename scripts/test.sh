#!/usr/bin/env bash
# Quick start 2: install what is missing, then the three stages of the test suite (CI runs all):
#   release     the ci preset (warnings are errors) and the whole suite;
#   sanitizers  the asan-ubsan preset (tests only) and the whole suite under ASan and UBSan;
#   fuzz        the fuzz preset and each libFuzzer harness of the readers for 30 s.
# REACHCAST_TEST_STAGES picks stages (e.g. "release"); arguments go to both ctest runs (e.g. -R cli).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
stages=${REACHCAST_TEST_STAGES:-release sanitizers fuzz}
stage() { echo "== reachcast tests: $1 ($(date +%T))"; }
for s in $stages; do
  case $s in
    release)
      stage "release build and suite"
      cmake --preset ci >/dev/null
      cmake --build --preset ci
      ctest --preset ci -j2 "$@"
      ;;
    sanitizers)
      stage "sanitizer build and suite"
      cmake --preset asan-ubsan >/dev/null
      cmake --build --preset asan-ubsan
      # The sharded-run test repeats an end-to-end experiment three times: the release stage runs
      # it; here Experiment.GeneralizationEndToEnd covers the same code once.
      ctest --preset asan-ubsan -j2 -E '^Experiment\.ShardedRunMergesToTheUnshardedRows$' "$@"
      ;;
    fuzz)
      stage "fuzz build and harnesses"
      scripts/fuzz.sh "${REACHCAST_FUZZ_SECONDS:-30}"
      ;;
    *)
      echo "reachcast: unknown test stage '$s' (expected release, sanitizers, fuzz)" >&2
      exit 2
      ;;
  esac
done
stage "done"
