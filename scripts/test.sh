#!/usr/bin/env bash
# The whole test suite: installs dependencies, builds, and runs every test with ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
# Formatting: every C++ file as the checked-in .clang-format says (scripts/check-format.sh).
"$here/scripts/check-format.sh"
cd "${AWEFARM_BUILD_DIR:-$here/build}"
ctest --output-on-failure -j "$(nproc)" "$@"
# Second stage (AWEFARM_SANITIZE_STAGE=0 skips it): the unit tests under ASan+UBSan and 60 s of
# scenario-parser fuzzing, in a separate clang build (scripts/sanitize.sh).
if [ "${AWEFARM_SANITIZE_STAGE:-1}" != 0 ]; then
  "$here/scripts/sanitize.sh"
fi
