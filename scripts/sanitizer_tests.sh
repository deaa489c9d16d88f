#!/usr/bin/env bash
# Runs the test suite of the sanitizer build (scripts/build_hardening.sh): any AddressSanitizer,
# LeakSanitizer or UndefinedBehaviorSanitizer report fails the test that caused it.
#   bash scripts/sanitizer_tests.sh [build folder, default build-asan] [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
shift || true
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0}"
export OMP_WAIT_POLICY=passive
# Left out under the sanitizers (each runs in the main build): the quickstart smoke run, whose
# minute becomes ten.
exclude='^smoke_quickstart_experiment$'
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -E "$exclude" "$@"
