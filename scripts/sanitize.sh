#!/usr/bin/env bash
# CI stage: the fast unit-test tier under AddressSanitizer + UndefinedBehaviorSanitizer, and the
# scenario-parser fuzzer (libFuzzer) for a bounded time, in a separate clang build directory.
#   AWEFARM_SAN_BUILD_DIR  build folder (default build-sanitize/)
#   AWEFARM_FUZZ_SECONDS   fuzzing time (default 60)
#   AWEFARM_SAN_TESTS      ctest name regex of the sanitized tier (default: input-facing and
#                          numerics tests verified clean under ASan+UBSan: scenario checking and
#                          overrides, aircraft files, atomic files, the bounded swept-area and
#                          packing/layout checks, the AD core and its derivative checks, the
#                          collocation, errors); AWEFARM_SAN_TESTS=all builds and runs every unit
#                          test but the CLI end-to-end and slow ones (on 2 loaded cores: build
#                          88 min, tests 3.7 min; 283 of 287 clean, see the commit message)
# Prints the number of fuzz inputs tried and findings; exits non-zero on any sanitizer report,
# failing test or fuzz finding.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AWEFARM_SAN_BUILD_DIR:-$here/build-sanitize}"
seconds="${AWEFARM_FUZZ_SECONDS:-60}"
jobs="$(nproc)"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DAWEFARM_SANITIZE=ON -DAWEFARM_FUZZ=ON -DBUILD_BENCHMARKS=OFF -DAWEFARM_PYTHON=OFF \
  "${launcher[@]}" >&2
default_tier="io_scenario_check_test|io_scenario_overrides_test|io_aircraft_file_test"
default_tier+="|io_atomic_file_test|study_swept_area_test|study_circle_packing_test"
default_tier+="|study_farm_layout_test|ad_elementary_test|ad_function_test"
default_tier+="|ad_derivative_check_test|ocp_collocation_test|core_error_test"
tier="${AWEFARM_SAN_TESTS:-$default_tier}"
if [ "$tier" = all ]; then
  cmake --build "$build" -j "$jobs" >&2
else
  cmake --build "$build" -j "$jobs" --target scenario_fuzz \
    $(echo "$tier" | tr '|' ' ') >&2
fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$here/scripts/lsan.supp"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
echo "== sanitizer stage: unit tests under ASan+UBSan ==" >&2
if [ "$tier" = all ]; then
  (cd "$build" && ctest --output-on-failure -j "$jobs" -LE "^apps$|slow")
else
  (cd "$build" && ctest --output-on-failure -j "$jobs" -R "^($tier)\.")
fi

echo "== fuzz stage: scenario parsers, ${seconds} s ==" >&2
corpus="$build/fuzz-corpus"
mkdir -p "$corpus" "$build/fuzz-findings"
cp "$here"/scenarios/*.toml "$corpus"/
log="$build/fuzz.log"
set +e
"$build/fuzz/scenario_fuzz" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
  -timeout=10 -print_final_stats=1 -artifact_prefix="$build/fuzz-findings/" "$corpus" 2>"$log"
rc=$?
set -e
runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)"
findings="$(find "$build/fuzz-findings" -type f | wc -l)"
echo "fuzz: ${runs} inputs tried, ${findings} finding(s), exit ${rc} (log: $log)"
if ((rc != 0 || findings != 0)); then
  tail -n 40 "$log" >&2
  exit 1
fi
