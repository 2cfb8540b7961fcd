#!/usr/bin/env bash
# Lays out a train/test split of a folder of pairs (human_one/, human_two/) with symbolic links:
# pairs 0, K, 2K, ... in name order go to DST/test, the others to DST/train.
#   scripts/split.sh ../shared/data/tro2016/training /tmp/tro-split 5
set -euo pipefail
src=$(cd "$1" && pwd); dst=$2; every=${3:-5}
for part in train test; do mkdir -p "$dst/$part/human_one" "$dst/$part/human_two"; done
i=0
for a in "$src"/human_one/*.csv; do
  name=$(basename "$a"); prefix=${name%%]*}]
  b=$(ls "$src"/human_two/"$prefix"*.csv)
  part=train; [ $((i % every)) -eq 0 ] && part=test
  ln -sf "$a" "$dst/$part/human_one/$name"; ln -sf "$b" "$dst/$part/human_two/$(basename "$b")"
  i=$((i + 1))
done
echo "$(ls "$dst/train/human_one" | wc -l) training and $(ls "$dst/test/human_one" | wc -l) test pairs in $dst"
