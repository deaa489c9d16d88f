#!/bin/bash
# The small sweep as a 4-task Slurm job array with the merge job after it (afterok), on a
# single-node Slurm started here (scripts/slurm/local_cluster.sh) and stopped at the end; the
# merged table must equal an unsharded `reefmap run` of the same config.
#   bash tests/cluster/slurm_sweep_test.sh REEFMAP SOURCE_DIR WORK_DIR
set -euo pipefail
REEFMAP=$(realpath "$1")
SRC=$(realpath "$2")
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(realpath "$WORK")
. "$SRC/tests/cluster/sweep_test_lib.sh"

# Unix socket paths are limited to 108 bytes: the daemons' state lives in a short /tmp folder.
cluster=$(mktemp -d /tmp/reefmap-slurm.XXXXXX)
cleanup() {
  bash "$SRC/scripts/slurm/local_cluster.sh" stop "$cluster" || true
  mkdir -p "$WORK/cluster_logs"
  cp "$cluster"/*.log "$cluster"/*.out "$cluster"/slurm.conf "$cluster"/jobcomp.txt "$WORK/cluster_logs/" 2>/dev/null || true
  rm -rf "$cluster"
}
trap cleanup EXIT
eval "$(bash "$SRC/scripts/slurm/local_cluster.sh" start "$cluster")"
sinfo

cd "$WORK"
ids=$(REEFMAP=$REEFMAP bash "$SRC/scripts/slurm/submit.sh" "$CONFIG" --shards 4 --cpus 1 \
  --runs runs --out merged | tail -n 1)
array=${ids% *}
merge=${ids#* }
echo "array job $array, merge job $merge"
# Wait for both (bounded: 20 minutes), then read their end states from the completion log.
for _ in $(seq 1200); do
  [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] || fail "jobs still queued after 20 minutes"
sleep 1
cat "$cluster/jobcomp.txt"
completed=$(grep -c "JobState=COMPLETED" "$cluster/jobcomp.txt" || true)
[ "$completed" -eq 5 ] || fail "$completed of 5 jobs (4 shards + merge) COMPLETED; see $WORK/slurm-*.out"
grep -q "JobId=$merge .*JobState=COMPLETED" "$cluster/jobcomp.txt" || fail "the merge job did not complete"
# The merge ran after the last shard ended (afterok), not alongside.
merge_start=$(grep "JobId=$merge " "$cluster/jobcomp.txt" | sed 's/.*StartTime=\([^ ]*\).*/\1/')
last_end=$(grep -v "JobId=$merge " "$cluster/jobcomp.txt" | sed 's/.*EndTime=\([^ ]*\).*/\1/' | sort | tail -n 1)
[[ "$merge_start" > "$last_end" || "$merge_start" == "$last_end" ]] \
  || fail "merge started $merge_start before the last shard ended $last_end"

reference_table
shard_logs=(slurm-reefmap-sweep-"${array}"_*.out)
[ "${#shard_logs[@]}" -eq 4 ] || fail "expected 4 shard logs, found ${#shard_logs[@]}"
check_sharded_runs runs merged/table_sweep_small.csv "${shard_logs[@]}"
for f in table_sweep_small.md table_sweep_small.tex table_sweep_small.macros.tex; do
  [ -s "merged/$f" ] || fail "merge job wrote no merged/$f"
done
ls merged/figures_sweep_small/runtime_room.png > /dev/null || fail "merge job drew no figures"
echo "PASS: Slurm array sweep (4 shards) + afterok merge"
