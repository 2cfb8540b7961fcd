#!/usr/bin/env bash
# Quick start 1: install what is missing, build, and run the main job on the embedded data.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target reachcast_cli
exec build/release/reachcast demo "$@"
