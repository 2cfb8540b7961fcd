#!/usr/bin/env bash
# `cmake --install` of the build into a temporary prefix, then what a user of that prefix does:
# a find_package(reachcast) consumer configured, built and run; the installed CLI finding its
# model, limits and embedded demo data; the installed Python module imported.
#   packaging_test.sh BUILD_DIR SOURCE_DIR GENERATOR CXX_COMPILER [PYTHON PYTHON_SITE_DIR]
# The consumer's compiler flags: $REACHCAST_CONSUMER_CXX_FLAGS.
set -euo pipefail
build=$1; src=$2; generator=$3; cxx=$4; python=${5:-}; site=${6:-}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > /dev/null

cmake -S "$src/tests/packaging" -B "$work/consumer" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="${REACHCAST_CONSUMER_CXX_FLAGS:-}" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$work/consumer" > /dev/null
"$work/consumer/consumer" "$prefix/share/reachcast/models/human23.urdf"

# The installed CLI: `demo --help` names the installed data, which is there, and not the source
# tree's data/ (which still exists here).
data=$prefix/share/reachcast/data
help=$("$prefix/bin/reachcast" demo --help)
grep -qF "$data" <<< "$help" || { echo "demo --help does not name $data:"; echo "$help"; exit 1; }
if grep -qF "$src/data" <<< "$help"; then
  echo "the installed demo --help names the source tree's $src/data:"; echo "$help"; exit 1
fi
test -f "$data/tro2016/scene.json" && test -f "$data/NOTICE.md"
# A prediction from installed files only: the installed model and limits, an installed recording.
recording=$(ls "$data"/tro2016/human_one/*.csv | head -1)
REACHCAST_MODEL_DIR=$prefix/share/reachcast/models "$prefix/bin/reachcast" predict \
  --recording "$recording" --preset aggressive -o "$work/prediction.csv"

if [ -n "$python" ]; then
  PYTHONPATH=$prefix/$site "$python" -c \
    "import reachcast, sys; sys.exit(not reachcast.__file__.startswith('$prefix'))"
  PYTHONPATH=$prefix/$site "$python" -c "import reachcast; print('python', reachcast.__version__)"
fi
echo "packaging: ok"
