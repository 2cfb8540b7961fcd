#!/usr/bin/env bash
# Installs the Debian packages reachcast needs to build, test, fuzz (clang and its libFuzzer and
# sanitizer runtimes) and benchmark (run as root).
# Does nothing when everything is already there.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev liburdfdom-dev liblbfgs-dev liblbfgspp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  python3 python3-numpy python3-matplotlib
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "reachcast: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  echo "reachcast: these Debian packages are missing; run this script as root: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
