#!/usr/bin/env bash
# Installs awefarm's dependencies (Debian packages, idempotent: present packages are skipped; the
# results page's browser library plotly.js from npm, pinned by package-lock.json, into the
# git-ignored node_modules/) and builds the project into build/ (clang, compiler-rt and libomp: the sanitizer and fuzz
# stage, scripts/sanitize.sh). Used by scripts/run.sh, scripts/test.sh and .ci/run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libfmt-dev nlohmann-json3-dev libcli11-dev libtomlplusplus-dev
  coinor-libipopt-dev libopenblas-dev libsundials-dev
  libplplot-dev plplot-driver-cairo
  libgtest-dev
  clang-format
  python3-dev python3-numpy python3-pytest pybind11-dev
  libpng-dev chromium  # headless rendering test of the HTML report (tests/plot/report_render_test.cpp)
  clang libclang-rt-14-dev libomp-dev
  libopenmpi-dev openmpi-bin  # the run engine's MPI backend, awefarm-mpi (docs/runs.md "Backends")
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Node.js and npm (npm ci of the results page's plotly.js; package.json, docs/figures.md): Debian's
# packages only when no node/npm is on the machine (a machine may carry a Node.js whose own npm
# conflicts with Debian's npm package).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
if ((${#missing[@]})); then
  echo "awefarm setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
# plotly.js for the results page of `awefarm report` (package.json pins the version, and
# package-lock.json its checksum): npm ci when node_modules/ does not hold the pinned version.
pinned="$(node -p "require('$here/package-lock.json').packages['node_modules/plotly.js-dist-min'].version")"
installed="$(node -p "try { require('$here/node_modules/plotly.js-dist-min/package.json').version } catch (e) { '' }")"
if [ "$pinned" != "$installed" ] || [ ! -f "$here/node_modules/plotly.js-dist-min/plotly.min.js" ]; then
  echo "awefarm setup: npm ci (plotly.js-dist-min $pinned)" >&2
  (cd "$here" && npm ci --ignore-scripts --no-audit --no-fund) >&2
fi
# `setup.sh --no-build` only installs (scripts/test.sh checks the formatting before it builds).
if [ "${1:-}" = --no-build ]; then exit 0; fi
build="${AWEFARM_BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" -j "$(nproc)" >&2
