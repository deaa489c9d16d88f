#!/bin/bash
# Regenerates the thesis' results with reefmap (see paper/README.md for what each output
# reproduces). Run from the repository root after building:
#   bash paper/reproduce.sh [--full] [--out paper/results]
# Default: the thesis' own experiments, as published and with reefmap's defaults (≈ 6 minutes
# on 2 cores). --full adds comparison.yaml, the full comparison of every mapper and fusion model
# (hours). paper/build.sh runs the same and typesets paper/build/reefmap.pdf around it.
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

echo "== Chapter 4 as published next to reefmap's defaults"
"$reefmap" run experiments/configs/thesis_as_published.yaml --runs "$runs" --quiet --format md \
  | tee "$out/table_thesis_as_published.md"

echo "== Figs. 4.1, 4.2, 4.4: superpixels, binary mask and segmented image of one room frame"
sequence=$(sed -n 's/^ *sequence_folder: *//p' "$runs/thesis_fig45/room/surfel_binary/1/config.resolved.yaml" | head -n 1)
for panel in rgb superpixels mask segmented; do
  "$reefmap" preview "$sequence" --frame 12 --scale 2 --panel "$panel" --class blue_object \
    --background-class floor --out "$out/fig4x_$panel.png"
done

echo "== Chapter 3, Figs. 3.8-3.13: terrain-relative diver following"
for m in diver_flat diver_sinusoidal diver_coral_reef diver_flat_thesis_tracker; do
  "$reefmap" simulate "$missions/$m.yaml" --out "$out/$m" --overwrite --quiet --no-sequence
done

echo "== Chapter 3 as published (every thesis preset at once); a mission that stops says why"
published=()
for m in diver_flat diver_sinusoidal diver_coral_reef; do
  if "$reefmap" simulate "$missions/${m}_as_published.yaml" --out "$out/${m}_as_published" \
       --overwrite --quiet --no-sequence; then
    published+=("$out/${m}_as_published")
  fi
done
"$reefmap" table --missions "$out"/diver_flat "$out"/diver_sinusoidal "$out"/diver_coral_reef \
  "${published[@]}" | tee "$out/table_missions.md"

echo "== Chapter 2: terrain following with NMPC over the fault scarp"
"$reefmap" simulate "$missions/terrain_fault_scarp.yaml" --out "$out/terrain_fault_scarp" \
  --overwrite --quiet --no-sequence

if [ "$full" = 1 ]; then
  echo "== Full comparison (comparison.yaml)"
  # One shard process per core, one run and one thread each, as the config's header says: then
  # every run's peak RSS is its own and its frame times have a core to themselves.
  bash scripts/run_shards.sh "$reefmap" experiments/configs/comparison.yaml "$runs" "$(nproc)" \
    "$out/run_comparison"
  "$reefmap" table "$runs/comparison" --config experiments/configs/comparison.yaml --format md \
    | tee "$out/table_comparison.md"
  "$reefmap" table "$runs/comparison" --config experiments/configs/comparison.yaml --format tex \
    --out "$out/table_comparison.tex"
  "$reefmap" figures "$runs/comparison" --out "$out/comparison_figures"
fi
echo "results in $out"
