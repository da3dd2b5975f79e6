#!/usr/bin/env bash
# CI stage: the unit tests under AddressSanitizer + UndefinedBehaviorSanitizer, and the
# scenario-parser fuzzer (libFuzzer) for a bounded time, in a separate clang build directory.
#   AWEFARM_SAN_BUILD_DIR  build folder (default build-sanitize/)
#   AWEFARM_FUZZ_SECONDS   fuzzing time (default 60)
#   AWEFARM_SAN_TESTS      the sanitized tier. Default (or `all`): the whole unit tier, i.e. every
#                          test executable but the CLI end-to-end tests of tests/apps/ and the
#                          files labelled slow, as tests/CMakeLists.txt lists them in
#                          <build>/unit_test_targets.txt (46 executables, 295 tests). `quick`: 12
#                          input-facing and numerics files (129 tests) for iterating. Anything
#                          else: a `|`-separated list of test executables. Measured cost and
#                          result of the tiers: CONTRIBUTING.md "Tests".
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
quick_tier="io_scenario_check_test|io_scenario_overrides_test|io_aircraft_file_test"
quick_tier+="|io_atomic_file_test|study_swept_area_test|study_circle_packing_test"
quick_tier+="|study_farm_layout_test|ad_elementary_test|ad_function_test"
quick_tier+="|ad_derivative_check_test|ocp_collocation_test|core_error_test"
tier="${AWEFARM_SAN_TESTS:-all}"
if [ "$tier" = all ]; then
  tier="$(paste -sd'|' "$build/unit_test_targets.txt")"
elif [ "$tier" = quick ]; then
  tier="$quick_tier"
fi
cmake --build "$build" -j "$jobs" --target scenario_fuzz $(echo "$tier" | tr '|' ' ') >&2

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$here/scripts/lsan.supp"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
echo "== sanitizer stage: unit tests under ASan+UBSan ==" >&2
(cd "$build" && ctest --output-on-failure -j "$jobs" -R "^($tier)\.")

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
