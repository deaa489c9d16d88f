#!/bin/bash
# The small sweep through GNU parallel, four shard processes at once sharing one runs folder
# and its dataset cache; the merged table must equal an unsharded `reefmap run`.
#   bash tests/cluster/parallel_sweep_test.sh REEFMAP SOURCE_DIR WORK_DIR
set -euo pipefail
REEFMAP=$(realpath "$1")
SRC=$(realpath "$2")
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(realpath "$WORK")
. "$SRC/tests/cluster/sweep_test_lib.sh"
command -v parallel > /dev/null || fail "GNU parallel not found (bash scripts/install_cluster_test_deps.sh)"

cd "$WORK"
# The documented command (scripts/slurm/README.md), with each shard's output kept (progress
# on, so that the logs show which shard rendered which dataset).
parallel --will-cite --jobs 4 --halt now,fail=1 --results logs \
  "$REEFMAP" run "$CONFIG" --runs runs --shard {}/4 ::: 1 2 3 4 \
  || fail "a shard failed: $(cat logs/1/*/stderr 2>/dev/null | tail -n 5)"
"$REEFMAP" table runs/$EXPERIMENT --config "$CONFIG" --format csv --out merged.csv
reference_table
check_sharded_runs runs merged.csv logs/1/*/stderr
# Shards 1 and 3 (and 2 and 4) map the same datasets: with a shared cache each is rendered
# once; more renderings than cache entries is duplicate work (not an error of the results).
renders=$(cat logs/1/*/stderr | tr '\r' '\n' | grep -c "^generate .*took" || true)
echo "note: $renders dataset renderings by the 4 shards for 4 cache entries"
echo "PASS: GNU parallel sweep (4 shards)"
