# Sourced by the script tests that read ../shared/data. `require_data DIR` returns if DIR is a
# folder; else it prints where the data was looked for and exits 77 (ctest: skipped), or 1 under
# CI=true, where missing data is a failure (the C++ tests: REACHCAST_REQUIRE_DATA in data.hpp).
require_data() {
  [ -d "$1" ] && return 0
  echo "shared data not found at $1 (set REACHCAST_DATA)"
  if [ "${CI:-}" = true ]; then echo "CI=true: missing data is a failure"; exit 1; fi
  exit 77
}
