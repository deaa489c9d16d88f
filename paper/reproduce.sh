#!/bin/bash
# Regenerates the thesis' results with reefmap (see paper/README.md for what each output
# reproduces). Run from the repository root after building:
#   bash paper/reproduce.sh [--full] [--out paper/results]
# Default: the thesis' own experiments (≈ 5 minutes on 2 cores). --full adds comparison.yaml,
# the full comparison of every mapper and fusion model (hours).
set -euo pipefail

out=paper/results
full=0
while [ $# -gt 0 ]; do
  case "$1" in
    --full) full=1 ;;
    --out) out="$2"; shift ;;
    *) echo "usage: bash paper/reproduce.sh [--full] [--out DIR]" >&2; exit 2 ;;
  esac
  shift
done
reefmap=./build/reefmap
if [ ! -x "$reefmap" ]; then
  echo "error: $reefmap not found; build first (see README.md)" >&2
  exit 1
fi
mkdir -p "$out"
runs="$out/runs"
missions=experiments/configs/missions

echo "== Chapter 4, Fig. 4.5 and §4.5: binary semantic surfels of the blue objects"
"$reefmap" run experiments/configs/thesis_fig45.yaml --runs "$runs" --quiet --format md \
  | tee "$out/table_fig45.md"
"$reefmap" run experiments/configs/thesis_fig45.yaml --runs "$runs" --quiet --format tex \
  > "$out/table_fig45.tex"
"$reefmap" figures "$runs/thesis_fig45" --out "$out/fig45"

echo "== Chapter 3, Figs. 3.8-3.13: terrain-relative diver following"
for m in diver_flat diver_sinusoidal diver_coral_reef diver_flat_thesis_tracker; do
  "$reefmap" simulate "$missions/$m.yaml" --out "$out/$m" --overwrite --quiet --no-sequence
done

echo "== Chapter 2: terrain following with NMPC over the fault scarp"
"$reefmap" simulate "$missions/terrain_fault_scarp.yaml" --out "$out/terrain_fault_scarp" \
  --overwrite --quiet --no-sequence

if [ "$full" = 1 ]; then
  echo "== Full comparison (comparison.yaml)"
  "$reefmap" run experiments/configs/comparison.yaml --runs "$runs" --jobs 2 --quiet --format md \
    | tee "$out/table_comparison.md"
  "$reefmap" table "$runs/comparison" --format tex --out "$out/table_comparison.tex"
  "$reefmap" figures "$runs/comparison" --out "$out/comparison_figures"
fi
echo "results in $out"
