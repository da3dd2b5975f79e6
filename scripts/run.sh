#!/usr/bin/env bash
# The main job: installs dependencies, builds, and runs awefarm's default scenario.
# Extra arguments are passed to `awefarm run` (e.g. --out results --quiet).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
exec "${AWEFARM_BUILD_DIR:-$here/build}/bin/awefarm" run "$@"
