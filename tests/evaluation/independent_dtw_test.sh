#!/usr/bin/env bash
# The DTW columns of an experiment's scores.csv, recomputed from its prediction files by the
# independent Python implementation (scripts/independent-dtw.py). Pair 0 of the split,
# [0235-0413], is scored against the oracle joint centres of ../shared/data.
#   independent_dtw_test.sh REACHCAST_BIN SOURCE_DIR DATA_DIR
set -euo pipefail
bin=$1; src=$2; data=${REACHCAST_DATA:-$3}
. "$src/tests/support/require_data.sh"
require_data "$data"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$src/scripts/split.sh" "$data/tro2016/training" "$work/split" 15 > /dev/null
"$bin" experiment generalization --train "$work/split/train" --test "$work/split/test" \
  --scene "$data/tro2016/scene.json" --methods aggressive,min-jerk,nearest-neighbour \
  --no-replan-rows --runs 1 --iterations 10 --threads 2 -o "$work/out" 2> /dev/null
report=$(python3 "$src/scripts/independent-dtw.py" "$work/out" "$work/split/test/human_one" \
  --reachcast "$bin" --oracle "$data/tro2016/joint-centres/human_one")
echo "$report"
# Every method on every test motion, and the oracle motion among them.
grep -qE '^(1[2-9]|[2-9][0-9]) rows checked \(([1-9])' <<< "$report" || { echo "too few rows or no oracle row"; exit 1; }
