#!/usr/bin/env bash
# The screenshots of the results page in docs/figures/ (README shows one; docs/figures.md):
# solves case B (M-AWES) on 10 intervals and a farm, writes the page of each with
# `awefarm report` and takes screenshots with headless Chromium (Debian package chromium).
# Usage: scripts/screenshots.sh [OUT_DIR]   (default docs/figures; the build in build/ or
# $AWEFARM_BUILD_DIR)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${AWEFARM_BUILD_DIR:-$here/build}/bin/awefarm"
out="$(realpath -m "${1:-$here/docs/figures}")"
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin" case B --intervals 10 --quiet --out "$work/case_B" > /dev/null
"$bin" farm --quiet --out "$work/farm" > /dev/null
"$bin" report --quiet "$work/case_B" > /dev/null
"$bin" report --quiet "$work/farm" > /dev/null
shot() {  # shot PAGE ANCHOR WIDTH HEIGHT FILE
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --force-device-scale-factor=1 --user-data-dir="$(mktemp -d -p "$work")" \
    --virtual-time-budget=30000 --window-size="$3,$4" --screenshot="$5" \
    "file://$1$2" > /dev/null 2>&1
  echo "$5"
}
page="$work/case_B/report.html"
shot "$page" "#only=sol1-scene" 1400 900 "$out/report_orbit_3d.png"
shot "$page" "#only=sol1-series" 1400 1100 "$out/report_time_series.png"
shot "$page" "#only=sol1-convergence" 1400 900 "$out/report_convergence.png"
shot "$page" "" 760 1200 "$out/report_760px.png"
shot "$work/farm/report.html" "#only=farms" 1400 800 "$out/report_farm.png"
# The print figures of the same solve and farm (docs/figures.md).
for f in orbit timeseries; do cp "$work/case_B/$f.png" "$out/print_$f.png"; echo "$out/print_$f.png"; done
cp "$work/farm/farm.png" "$out/print_farm.png"; echo "$out/print_farm.png"
