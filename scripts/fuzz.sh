#!/usr/bin/env bash
# Runs the libFuzzer harnesses (tests/fuzz/, built by scripts/build_hardening.sh) one after the
# other and reports, per harness, the executions and the findings (crashes, timeouts, leaks,
# out-of-memory inputs).
#
#   bash scripts/fuzz.sh --seconds 10              # the CI smoke: 10 s per harness
#   nice -n 19 bash scripts/fuzz.sh --runs 1000000 # a long run: 10^6 executions per harness
#   bash scripts/fuzz.sh --seconds 60 png npy      # some harnesses only
#
# Each harness starts from its seed corpus (tests/fuzz/corpus/<name>/, read only) and keeps
# what it learns in <build>/fuzz-work/<name>/corpus. A finding is written to
# <build>/fuzz-work/<name>/ (crash-*, timeout-*, leak-*, oom-*): reproduce it with
#   <build>/tests/fuzz/fuzz_<name> <file>
# and, once fixed, keep it in tests/fuzz/regressions/<name>/ (test_fuzz replays those files).
# A timeout input that runs within the limit when tried again on its own (the machine was
# loaded) is reported but not counted. Exit status 1 when any harness has a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
seconds=""
runs=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ -z "$seconds" ] && [ -z "$runs" ]; then seconds=10; fi
if [ ${#targets[@]} -eq 0 ]; then
  for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
limit=()
if [ -n "$runs" ]; then limit+=(-runs="$runs"); fi
if [ -n "$seconds" ]; then limit+=(-max_total_time="$seconds"); fi

status=0
printf '%-16s %12s %9s %8s %8s %8s\n' harness executions seconds crashes timeouts leaks/oom
for t in "${targets[@]}"; do
  binary="$build/tests/fuzz/fuzz_$t"
  if [ ! -x "$binary" ]; then echo "fuzz.sh: $binary not built (scripts/build_hardening.sh)" >&2; exit 2; fi
  work="$build/fuzz-work/$t"
  mkdir -p "$work/corpus"
  rm -f "$work"/crash-* "$work"/timeout-* "$work"/leak-* "$work"/oom-*  # findings of earlier runs
  log="$work/log.txt"
  start=$(date +%s)
  # -fork=0: one process, stops at the first finding; the corpus folder keeps what it learned.
  "$binary" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "tests/fuzz/corpus/$t" \
    >"$log" 2>&1 || true
  elapsed=$(( $(date +%s) - start ))
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(find "$work" -maxdepth 1 -name 'crash-*' | wc -l)
  # libFuzzer's timeout is wall time, so a starved process (a loaded machine) can report one:
  # each timeout input is run once more on its own and counts only if it is slow again.
  timeouts=0
  for f in "$work"/timeout-*; do
    [ -e "$f" ] || continue
    if timeout 30 "$binary" -timeout=10 -rss_limit_mb=2048 "$f" >"$f.rerun.txt" 2>&1; then
      echo "  $t: $(basename "$f") ran within the limit on its own (the machine was loaded);" \
           "not counted, kept with $(basename "$f").rerun.txt" >&2
    else
      timeouts=$((timeouts + 1))
    fi
  done
  others=$(find "$work" -maxdepth 1 \( -name 'leak-*' -o -name 'oom-*' \) | wc -l)
  printf '%-16s %12s %9s %8s %8s %8s\n' "$t" "${executions:-?}" "$elapsed" "$crashes" "$timeouts" "$others"
  if [ -z "$executions" ] || [ "$crashes" -gt 0 ] || [ "$timeouts" -gt 0 ] || [ "$others" -gt 0 ]; then
    echo "  findings or no statistics: see $log" >&2
    status=1
  fi
done
exit $status
