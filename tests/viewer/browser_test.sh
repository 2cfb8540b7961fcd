#!/usr/bin/env bash
# `reachcast view` on an embedded pair with a prediction and online updates, checked in headless Chromium by
# browser_test.mjs; its screenshot is left at SCREENSHOT. Skipped (exit 77) when node,
# playwright-core, Debian's chromium or the bundled viewer is missing; under CI=true that fails.
#   browser_test.sh REACHCAST_BIN SOURCE_DIR SCREENSHOT
set -euo pipefail
bin=$1; src=$2; screenshot=$3
skip() {
  if [ "${CI:-}" = true ]; then echo "FAIL: $1 (CI=true: the browser test must run)"; exit 1; fi
  echo "SKIP: $1"; exit 77
}
command -v node > /dev/null || skip "node not found (scripts/install-deps.sh installs it)"
[ -f "$src/viewer/node_modules/playwright-core/package.json" ] ||
  skip "viewer/node_modules/playwright-core missing (scripts/install-deps.sh installs it)"
[ -x "${REACHCAST_CHROMIUM:-/usr/bin/chromium}" ] ||
  skip "${REACHCAST_CHROMIUM:-/usr/bin/chromium} not found (Debian package chromium)"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
data=$src/data/tro2016
active="$data/human_one/[0282-0414]_human1_.csv"
partner="$data/human_two/[0282-0414]_human2_.csv"
"$bin" predict --recording "$active" --partner "$partner" --scene "$data/scene.json" \
  --preset conservative --threads 1 -o "$work/conservative.csv" > /dev/null
# Online updates over the same reach: a quickly learned online model, streamed.
"$bin" learn --recordings "$data/human_one" --partners "$data/human_two" --scene "$data/scene.json" \
  --online --samples 8 --regularizer 0.01 --set ioc.max_iterations=100 -o "$work/w.json" 2> /dev/null
paste -d, "$active" "$partner" | "$bin" stream --weights "$work/w.json" --scene "$data/scene.json" \
  --set num_waypoints=30 --set iterations=4 --set first_iterations=8 > "$work/online.jsonl" 2> /dev/null
if ! "$bin" view --recording "$active" --partner "$partner" --scene "$data/scene.json" \
  --prediction "$work/conservative.csv" --online "$work/online.jsonl" -o "$work/view.html" \
  2> "$work/err"; then
  grep -q "built without the browser viewer" "$work/err" && skip "$(cat "$work/err")"
  cat "$work/err"; exit 1
fi
node "$src/tests/viewer/browser_test.mjs" "$src/viewer" "$work/view.html" "$screenshot" \
  "recorded=$active" "partner=$partner" "conservative=$work/conservative.csv" \
  "online=$work/online.jsonl"
