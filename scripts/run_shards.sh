#!/bin/bash
# Runs one experiment config as N shard processes on one machine and waits for them all:
#   bash scripts/run_shards.sh REEFMAP CONFIG RUNS N LOG_PREFIX [reefmap run options…]
# Each shard (`reefmap run --shard i/N`) runs one run at a time with ⌊cores / N⌋ threads (at
# least 1), so that every run's peak RSS is its own (runs sharing a process record it as not
# measured) and the shards do not oversubscribe the cores. Shard i writes LOG_PREFIX_i.log (keep
# it outside RUNS, e.g. logs/NAME).
# When a shard fails, every shard's log goes to stderr and the script exits 1 after the others
# have finished (a shard's complete runs stay valid; rerunning resumes). Merge the shards with
# `reefmap table RUNS/<experiment> --config CONFIG`.
set -euo pipefail

if [ $# -lt 5 ]; then
  echo "usage: bash scripts/run_shards.sh REEFMAP CONFIG RUNS N LOG_PREFIX [reefmap run options...]" >&2
  exit 2
fi
reefmap=$1 config=$2 runs=$3 shards=$4 log_prefix=$5
shift 5
case "$shards" in
  '' | *[!0-9]* | 0) echo "run_shards.sh: N must be a positive integer, got '$shards'" >&2; exit 2 ;;
esac
threads=$(( $(nproc) / shards ))
[ "$threads" -ge 1 ] || threads=1

mkdir -p "$(dirname "$log_prefix")"
pids=()
# Stopped itself (Ctrl-C, a job's time limit), the script stops its shards and waits for them:
# each removes its run in progress and keeps its complete runs, so rerunning resumes.
trap 'kill -INT "${pids[@]}" 2>/dev/null; wait; echo "run_shards.sh: stopped" >&2; exit 130' INT TERM
for i in $(seq 1 "$shards"); do
  "$reefmap" run "$config" --runs "$runs" --shard "$i/$shards" --threads "$threads" --quiet "$@" \
    > "${log_prefix}_$i.log" 2>&1 &
  pids+=("$!")
done
failed=0
for pid in "${pids[@]}"; do
  wait "$pid" || failed=1
done
if [ "$failed" = 1 ]; then
  for i in $(seq 1 "$shards"); do cat "${log_prefix}_$i.log" >&2; done
  echo "run_shards.sh: reefmap run $config failed" >&2
  exit 1
fi
