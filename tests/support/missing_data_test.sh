#!/usr/bin/env bash
# Without the shared data, the tests that read it are skipped with a message naming where it was
# looked for, and under CI=true they fail; tests that need no data still pass. Checked on a gtest
# binary (REACHCAST_REQUIRE_DATA) and on a script test (require_data / bad_input_test.py).
#   missing_data_test.sh GTEST_BINARY SOURCE_DIR REACHCAST_BIN PYTHON
set -uo pipefail
gtest=$1; src=$2; bin=$3; python=$4
filter='ReadRecording.*'  # two tests read the data, one does not
missing=/nonexistent/reachcast-shared-data
fail() { echo "FAIL: $*"; echo "$out"; exit 1; }

out=$(env -u CI REACHCAST_DATA=$missing "$gtest" --gtest_filter="$filter" 2>&1); code=$?
[ $code -eq 0 ] || fail "without data and CI the binary exits $code, expected 0 (skipped)"
grep -q "shared data not found at $missing (set REACHCAST_DATA)" <<< "$out" || fail "no message"
grep -q '\[  SKIPPED \] 2 tests' <<< "$out" || fail "expected 2 skipped tests"
grep -q '\[  PASSED  \] 1 test' <<< "$out" || fail "the test without data did not pass"

out=$(CI=true REACHCAST_DATA=$missing "$gtest" --gtest_filter="$filter" 2>&1); code=$?
[ $code -ne 0 ] || fail "under CI=true missing data passed"
grep -q '\[  FAILED  \] 2 tests' <<< "$out" || fail "expected 2 failed tests under CI=true"
grep -q "CI=true: missing data is a failure" <<< "$out" || fail "no CI message"

script=(env REACHCAST_DATA=$missing "$python" "$src/tests/apps/bad_input_test.py" "$bin" "$src"
        "$src/../shared/data" recording-empty)
out=$(env -u CI "${script[@]}" 2>&1); code=$?
[ $code -eq 77 ] || fail "the script test exits $code without data, expected 77 (skipped)"
out=$(CI=true "${script[@]}" 2>&1); code=$?
[ $code -eq 1 ] || fail "the script test exits $code under CI=true without data, expected 1"
echo "missing data: skipped without CI, failed under CI=true"
