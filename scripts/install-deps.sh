#!/usr/bin/env bash
# Installs the Debian packages reachcast needs to build, test, fuzz (clang and its libFuzzer and
# sanitizer runtimes) and benchmark (run as root), and the npm packages of the browser viewer
# (viewer/node_modules). Does nothing when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev liburdfdom-dev liblbfgs-dev liblbfgspp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  chromium parallel
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm build the viewer; Debian's unless some other node is already on the PATH.
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "reachcast: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "reachcast: these Debian packages are missing; run this script as root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The viewer's npm packages, exactly as locked; npm ci again only when the lock file changed.
if ! cmp -s viewer/package-lock.json viewer/node_modules/.reachcast-lock; then
  echo "reachcast: installing the viewer's npm packages (viewer/package-lock.json)" >&2
  (cd viewer && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
  cp viewer/package-lock.json viewer/node_modules/.reachcast-lock
fi
