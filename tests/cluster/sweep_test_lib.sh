# Shared by the cluster sweep tests (sourced): the unsharded reference run of the small sweep
# and the checks every sharded sweep must pass.
#   REEFMAP: the binary; SRC: the source tree; WORK: this test's folder (emptied first).

CONFIG=$SRC/tests/cluster/sweep_small.yaml
EXPERIMENT=sweep_small
RUNS_IN_MATRIX=8

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# The quality table of one unsharded `reefmap run` of the same config, as CSV (full precision).
reference_table() {
  "$REEFMAP" run "$CONFIG" --runs "$WORK/reference" --quiet --format csv > "$WORK/reference.csv" \
    || fail "the unsharded reference run failed"
  [ "$(wc -l < "$WORK/reference.csv")" -eq 5 ] || fail "reference table: expected a header and 4 rows"
}

# check_sharded_runs RUNS MERGED_CSV SHARD_LOG...: every run of the matrix exactly once, no
# staging leftovers, a dataset cache of one entry per dataset and seed, each shard's plan line,
# and the merged table equal to the reference.
check_sharded_runs() {
  local runs=$1 merged=$2
  shift 2
  local complete
  complete=$(find "$runs/$EXPERIMENT" -name run.json | wc -l)
  [ "$complete" -eq "$RUNS_IN_MATRIX" ] || fail "$complete complete runs in $runs, expected $RUNS_IN_MATRIX"
  if find "$runs" -name '.*partial*' | grep -q .; then
    fail "staging folders left in $runs: $(find "$runs" -name '.*partial*' | tr '\n' ' ')"
  fi
  local cached
  cached=$(find "$runs/.cache" -mindepth 1 -maxdepth 1 -type d ! -name '.*' | wc -l)
  [ "$cached" -eq 4 ] || fail "$cached dataset cache entries in $runs/.cache, expected 4 (2 datasets x 2 seeds)"
  for entry in "$runs"/.cache/*/; do
    [ -f "$entry/sequence.yaml" ] || fail "cache entry $entry has no sequence.yaml"
    local frames
    frames=$(grep -v '^#' "$entry/rgb.txt" | grep -c . || true)
    [ "$frames" -eq 10 ] || fail "cache entry $entry lists $frames frames in rgb.txt, expected 10"
  done
  local log
  for log in "$@"; do
    grep -q "sweep_small: 8 runs; shard [1-4]/4: 2 runs (25.0 %)" "$log" \
      || fail "$log lacks the shard's plan line: $(head -n 3 "$log")"
  done
  [ -s "$merged" ] || fail "no merged table $merged"
  if ! diff -u "$WORK/reference.csv" "$merged"; then
    fail "the merged table of the shards differs from the unsharded run's"
  fi
  echo "merged table of 4 shards equals the unsharded run's:"
  cat "$merged"
}
