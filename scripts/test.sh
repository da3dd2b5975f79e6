#!/usr/bin/env bash
# The whole test suite: installs dependencies, builds, and runs every test with ctest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" --no-build
# Formatting first (seconds; a misformatted file fails before the build): every C++ file as the
# checked-in .clang-format says (scripts/check-format.sh).
"$here/scripts/check-format.sh"
# The build CI tests: the benchmarks (bench/, built by default for developers) are left out
# (AWEFARM_BUILD_BENCHMARKS=ON builds them here too).
build="${AWEFARM_BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_BENCHMARKS="${AWEFARM_BUILD_BENCHMARKS:-OFF}" >&2
cmake --build "$build" -j "$(nproc)" >&2
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"
# Second stage (AWEFARM_SANITIZE_STAGE=0 skips it): the unit tests under ASan+UBSan and 60 s of
# scenario-parser fuzzing, in a separate clang build (scripts/sanitize.sh).
if [ "${AWEFARM_SANITIZE_STAGE:-1}" != 0 ]; then
  "$here/scripts/sanitize.sh"
fi
