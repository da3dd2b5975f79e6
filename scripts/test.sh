#!/usr/bin/env bash
# The whole test suite: installs dependencies, builds, and runs every test with ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "${AWEFARM_BUILD_DIR:-$here/build}"
ctest --output-on-failure -j "$(nproc)" "$@"
