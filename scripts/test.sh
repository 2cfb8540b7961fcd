#!/usr/bin/env bash
# Quick start 2: install what is missing, build everything with warnings as errors, run all tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci -j2 "$@"
