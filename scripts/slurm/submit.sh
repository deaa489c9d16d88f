#!/bin/bash
# Submits a sharded sweep to Slurm: an array of N shard tasks (sweep.sbatch), then the merge
# (merge.sbatch) once all of them succeeded. Prints the two job ids.
#   bash scripts/slurm/submit.sh CONFIG [--shards N] [--runs DIR] [--out DIR] [--cpus C]
#                                [-- extra sbatch options, e.g. --partition=long --time=4:00:00]
# REEFMAP names the binary (default: ./build/reefmap, made absolute); the jobs start in the
# current folder.
set -euo pipefail

usage() {
  echo "usage: bash scripts/slurm/submit.sh CONFIG [--shards N] [--runs DIR] [--out DIR] [--cpus C] [-- sbatch options]" >&2
  exit 2
}
[ $# -ge 1 ] || usage
config=$1
shift
shards=8
runs=runs
out=
cpus=2
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift ;;
    --runs) runs=$2; shift ;;
    --out) out=$2; shift ;;
    --cpus) cpus=$2; shift ;;
    --) shift; extra=("$@"); break ;;
    *) usage ;;
  esac
  shift
done
[ -f "$config" ] || { echo "submit: $config: no such config" >&2; exit 1; }
case "$shards" in ''|*[!0-9]*|0) echo "submit: --shards must be a positive integer" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
reefmap=${REEFMAP:-./build/reefmap}
[ -x "$reefmap" ] || { echo "submit: $reefmap is not executable (build first, or set REEFMAP)" >&2; exit 1; }
export REEFMAP=$(cd "$(dirname "$reefmap")" && pwd)/$(basename "$reefmap")
out=${out:-$runs/merged}

# What the sweep will cost, before it is queued (the same line every shard prints).
"$REEFMAP" run "$config" --runs "$runs" --shard "1/1" --dry-run >&2 || true

array=$(sbatch --parsable --array="1-$shards" --cpus-per-task="$cpus" --export=ALL "${extra[@]}" \
  "$here/sweep.sbatch" "$config" "$runs")
array=${array%%;*}
# --kill-on-invalid-dep: when a shard fails, the merge is cancelled instead of pending forever.
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --export=ALL "${extra[@]}" \
  "$here/merge.sbatch" "$config" "$runs" "$out")
merge=${merge%%;*}
echo "sweep array job $array ($shards shards), merge job $merge (after all succeed) -> $out"
echo "$array $merge"
