#!/usr/bin/env bash
# Builds and runs a chosen part of the test suite in the sanitizer build (clang,
# AddressSanitizer + UndefinedBehaviorSanitizer, configured by scripts/build_hardening.sh): any
# AddressSanitizer, LeakSanitizer or UndefinedBehaviorSanitizer report fails the binary that
# caused it, and the script exits non-zero.
#   bash scripts/sanitizer_tests.sh [build folder, default build-asan] [gtest arguments…]
#
# Which tests, and why. The whole suite takes about 22 CPU-minutes in the Release build and
# three to ten times that under the sanitizers, more than the CI run can spend next to the main
# suite, the paper and the cluster tests (it must stay well under 40 minutes on 2 cores). The
# sanitizers run where outside bytes are parsed and where the C++ indexes memory itself:
#   test_fuzz              every fuzz target over its seed corpus and every regression input
#   test_datasets_io       PNG, .npy, TUM, ICL-NUIM, sequence.yaml and YAML loading, output
#                          paths, staging folders and locks
#   test_datasets_map_io   PLY and PCD readers and writers, damaged files
#   test_eval              scoring: the coverage grid, closest points on the mesh, class area,
#                          fusion gain, semantic and trajectory metrics, tables (32 s)
#   test_experiments       experiment configs, the one YAML loader's call sites, limits,
#                          preflight, options binding, segmentation files and the run store —
#                          without the suites that run whole experiments (Runner, EvaluateFiles,
#                          Figures: over 15 CPU-minutes under the sanitizers, mapping code the
#                          core suites cover) and the timing and death tests
#   test_core_geometry, test_core_superpixel, test_core_surfel, test_core_semantics,
#   test_core_segmentation,
#   test_core_baselines    the geometry, SLIC, surfel, semantic-fusion, segmenter and
#                          baseline-map code
# Left out (each runs in the main build): test_apps (every test starts the CLI, the run-store
# tests kill and restart sweeps: minutes each under the sanitizers), the simulator, rendering,
# figure and generation suites (long loops over rendered images, the same code paths the
# selected suites cover on smaller inputs), and the quickstart smoke run.
# An entry "binary=filter" runs that binary with --gtest_filter=filter.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
shift || true
tests=(test_fuzz test_datasets_io test_datasets_map_io test_eval
       "test_experiments=-Runner.*:EvaluateFiles.*:Figures.*:InterruptDeathTest*:LoadWarning.*:LoadMonitor.*"
       test_core_geometry test_core_superpixel test_core_surfel test_core_semantics
       test_core_segmentation test_core_baselines)
binaries=("${tests[@]%%=*}")

cmake --build "$build" -j"$(nproc)" --target "${binaries[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0}"
logs="$build/sanitizer-logs"
mkdir -p "$logs"
start=$(date +%s)
# Two binaries at a time; each writes its own log, printed when it fails.
status=0
printf '%s\n' "${tests[@]}" | xargs -P "$(nproc)" -I{} bash -c \
  'name=${1%%=*}; filter=(); [ "$name" != "$1" ] && filter=(--gtest_filter="${1#*=}")
   "$0/tests/$name" --gtest_brief=1 "${filter[@]}" "${@:2}" >"$0/sanitizer-logs/$name.txt" 2>&1 \
     && echo "sanitizer_tests.sh: $name clean" \
     || { echo "sanitizer_tests.sh: $name FAILED"; cat "$0/sanitizer-logs/$name.txt"; exit 1; }' \
  "$build" {} "$@" || status=1
tests_run=$(awk '/^\[  PASSED  \]/ {n += $4} END {print n + 0}' "$logs"/*.txt)
echo "sanitizer_tests.sh: ${tests_run:-0} tests passed in ${#binaries[@]} binaries, $(( $(date +%s) - start )) s"
exit $status
