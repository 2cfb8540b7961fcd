#!/usr/bin/env bash
# A run split into two shards by GNU parallel and merged gives the outputs of one unsharded run:
# the same scores.csv rows and prediction files, byte for byte.
#   shard_test.sh REACHCAST_BIN SOURCE_DIR DATA_DIR
set -euo pipefail
bin=$1; src=$2; data=${REACHCAST_DATA:-$3}
. "$src/tests/support/require_data.sh"
require_data "$data"
if ! command -v parallel >/dev/null; then
  if [ "${CI:-}" = true ]; then echo "GNU parallel is missing (scripts/install-deps.sh)"; exit 1; fi
  echo "skipped: GNU parallel is not installed"; exit 77
fi
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$src/scripts/split.sh" "$data/tro2016/training" "$work/split" 12 > /dev/null
args=(--train "$work/split/train" --test "$work/split/test" --scene "$data/tro2016/scene.json"
      --methods ioc,aggressive,min-jerk,nearest-neighbour,gmm-gmr-30 --runs 2 --seed 3
      --samples 8 --iterations 6 --replan-iterations 2 --threads 1)
"$bin" experiment generalization "${args[@]}" -o "$work/whole" 2> /dev/null > /dev/null
parallel --halt now,fail=1 "$bin" experiment generalization "${args[@]}" --shard {}/2 \
  -o "$work/part{}" ">" /dev/null "2>" /dev/null ::: 1 2
"$bin" experiment merge "$work/part1" "$work/part2" -o "$work/merged" 2> /dev/null > /dev/null
cmp "$work/whole/scores.csv" "$work/merged/scores.csv"
diff -r "$work/whole/predictions" "$work/merged/predictions"
rows=$(($(wc -l < "$work/whole/scores.csv") - 1))
part_rows=$(grep -c '"row"' "$work/part1/part.json" "$work/part2/part.json" | awk -F: '{s += $2} END {print s}')
[ "$rows" -eq "$part_rows" ] || { echo "the parts hold $part_rows rows, the run $rows"; exit 1; }
[ "$(grep -c '"row"' "$work/part1/part.json")" -gt 0 ] && [ "$(grep -c '"row"' "$work/part2/part.json")" -gt 0 ]
# Every shard learns the weights identically (only the timings of the learning differ).
python3 -c 'import json,sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
sys.exit(0 if (a["weights"], a["normalization"]) == (b["weights"], b["normalization"]) else 1)' \
  "$work/whole/weights-noreplan.json" "$work/merged/weights-noreplan.json"
# A part cannot be merged alone, nor twice.
if "$bin" experiment merge "$work/part1" -o "$work/bad" 2> "$work/err"; then exit 1; fi
grep -q "shard 2/2 is missing" "$work/err"
if "$bin" experiment merge "$work/part1" "$work/part1" -o "$work/bad" 2> "$work/err"; then exit 1; fi
grep -q "given twice" "$work/err"
echo "sharded and merged: $rows rows identical to the unsharded run"
