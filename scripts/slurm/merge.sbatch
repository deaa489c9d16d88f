#!/bin/bash
# After every shard of a sweep succeeded (submitted with --dependency=afterok:<array job>):
# merges the runs into one table (Markdown, LaTeX, CSV and the LaTeX macros of every cell) and
# draws the figures. Submitted by scripts/slurm/submit.sh; by hand:
#   sbatch --dependency=afterok:JOBID --kill-on-invalid-dep=yes scripts/slurm/merge.sbatch CONFIG RUNS OUT
#SBATCH --job-name=reefmap-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch merge.sbatch CONFIG RUNS OUT" >&2
  exit 2
fi
config=$1
runs=$2
out=$3
reefmap=${REEFMAP:-reefmap}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
# The experiment's folder below RUNS, from the config's `experiment:` key.
experiment=$(sed -n 's/^experiment:[[:space:]]*\([^[:space:]#]*\).*/\1/p' "$config" | head -n 1)
if [ -z "$experiment" ] || [ ! -d "$runs/$experiment" ]; then
  echo "merge: no runs of '$experiment' in $runs (config $config)" >&2
  exit 1
fi
mkdir -p "$out"
for format in md tex csv macros; do
  ext=$format
  [ "$format" = macros ] && ext=macros.tex
  "$reefmap" table "$runs/$experiment" --config "$config" --format "$format" \
    --out "$out/table_$experiment.$ext"
done
"$reefmap" figures "$runs/$experiment" --out "$out/figures_$experiment" > /dev/null
echo "merged $(ls "$out" | wc -l) files into $out"
