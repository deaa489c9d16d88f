#!/bin/bash
# Builds paper/build/reefmap.pdf from the runs: runs the experiments and missions the paper
# needs, writes its tables (`reefmap table --format tex`), the macros its sentences quote
# (`--format macros`) and its figures (`reefmap figures`, `reefmap simulate`, `reefmap preview
# --panel`) into paper/build/generated/, then latexmk. From the repository root, after building
# reefmap and running scripts/install_paper_deps.sh:
#   bash paper/build.sh            # small: the quickstart as the baseline comparison (minutes)
#   bash paper/build.sh --full     # the whole sweeps: comparison.yaml and every section (hours)
# Options: --jobs N (runs in parallel, default 2), --reefmap PATH (default ./build/reefmap).
# Runs are kept in paper/build/runs/ and reused (a second build only re-renders the PDF);
# delete the folder to rerun everything.
#
# Sections are wired to configs by file name (the table below). A section whose config is not
# in experiments/configs/, or that is full-build only, is left out with a visible note in the PDF.
set -euo pipefail

full=0
jobs=2
reefmap=./build/reefmap
while [ $# -gt 0 ]; do
  case "$1" in
    --full) full=1 ;;
    --jobs) jobs=$2; shift ;;
    --reefmap) reefmap=$2; shift ;;
    *) echo "usage: bash paper/build.sh [--full] [--jobs N] [--reefmap PATH]" >&2; exit 2 ;;
  esac
  shift
done
cd "$(dirname "$0")/.."
[ -x "$reefmap" ] || { echo "paper/build.sh: $reefmap not found; build reefmap first (README.md)" >&2; exit 1; }
reefmap=$(realpath "$reefmap")
for tool in latexmk pdflatex; do
  command -v "$tool" > /dev/null || {
    echo "paper/build.sh: $tool not found; run: bash scripts/install_paper_deps.sh" >&2
    exit 1
  }
done
start=$(date +%s)
build=paper/build
gen=$build/generated
runs=$build/runs
sims=$build/missions
configs=experiments/configs
mkdir -p "$gen" "$runs" "$sims"
rm -f "$gen"/*.tex "$gen"/*.md "$gen"/*.log
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

flags=$gen/flags.tex
echo "% Which sections this build holds (written by paper/build.sh)." > "$flags"
flag() { echo "\\newif\\if$1 \\$1$2" >> "$flags"; }  # flag NAME true|false
note() {  # note NAME TEXT: why a section is left out, shown in the PDF
  printf '\\newcommand{\\%sNote}{%s}\n' "$1" "$2" >> "$flags"
}
if [ "$full" = 1 ]; then flag fullbuild true; else flag fullbuild false; fi

escape_tex() { LC_ALL=C tr -cd '\11\12\40-\176' | sed -e 's/\\/\\textbackslash{}/g' -e 's/[&%$#_{}]/\\&/g' -e 's/~/\\textasciitilde{}/g' -e 's/\^/\\textasciicircum{}/g'; }
experiment_of() { sed -n 's/^experiment:[[:space:]]*\([^[:space:]#]*\).*/\1/p' "$1" | head -n 1; }

# run_config NAME CONFIG: runs the config, then its table (tex), its macros (named NAME) and
# its figures.
run_config() {
  local name=$1 config=$2 experiment
  experiment=$(experiment_of "$config")
  echo "== $name: $config"
  # The runs folder belongs to this script: runs of an older config or binary are re-run.
  bash scripts/run_shards.sh "$reefmap" "$config" "$runs" "$jobs" "$gen/run_$name" --replace-changed
  "$reefmap" table "$runs/$experiment" --config "$config" --format md --out "$gen/table_$name.md"
  "$reefmap" table "$runs/$experiment" --config "$config" --format tex --out "$gen/table_$name.tex"
  "$reefmap" table "$runs/$experiment" --config "$config" --format macros --name "$name" \
    --out "$gen/macros_$name.tex"
  "$reefmap" figures "$runs/$experiment" --out "$build/figures/$name" --no-svg > /dev/null
}

# section NAME SMALL_CONFIG FULL_CONFIG: a comparison section, on SMALL_CONFIG in the small
# build (empty: full build only) and FULL_CONFIG in the full one.
section() {
  local name=$1 small=$2 large=$3 config shown
  config=$([ "$full" = 1 ] && echo "$large" || echo "$small")
  shown=$(echo "${config:-$large}" | escape_tex)
  if [ -z "$config" ]; then
    flag "have$name" false
    note "$name" "This section needs the whole sweep \\texttt{$shown}: it is in the full build only (\\texttt{bash paper/build.sh --full})."
  elif [ ! -f "$configs/$config" ]; then
    flag "have$name" false
    note "$name" "This section reads \\texttt{experiments/configs/$shown}, which is not in this checkout; the build leaves it out."
  else
    run_config "$name" "$configs/$config"
    flag "have$name" true
    echo "\\newcommand{\\${name}Config}{\\texttt{$shown}}" >> "$flags"
  fi
}

# --- Chapter 4: the thesis' own mapping experiment, as published and with reefmap's defaults.
run_config fig45 "$configs/thesis_fig45.yaml"
run_config published "$configs/thesis_as_published.yaml"

# Single-frame figures (Figs. 4.1, 4.2, 4.4) of one frame of the room the fig45 runs mapped.
sequence=$(sed -n 's/^ *sequence_folder: *//p' "$runs/thesis_fig45/room/surfel_binary/1/config.resolved.yaml" | head -n 1)
[ -d "$sequence" ] || { echo "paper/build.sh: the room sequence $sequence is gone" >&2; exit 1; }
frame=12
panel() { "$reefmap" preview "$sequence" --frame "$frame" --scale 2 --out "$build/figures/frame_$1.png" --overwrite --panel "$@" > /dev/null; }
mkdir -p "$build/figures"
panel rgb
panel superpixels
panel mask --class blue_object --background-class floor
panel segmented --class blue_object --background-class floor
echo "\\newcommand{\\figFrame}{$frame}" >> "$flags"

# --- Chapters 2-3: missions, reefmap's defaults and the thesis as published.
mission() {  # mission NAME: simulate it; a mission that stops leaves a note with its reason
  local name=$1 log
  log=$sims/$name.log
  if "$reefmap" simulate "$configs/missions/$name.yaml" --out "$sims/$name" --overwrite --quiet \
       --no-sequence > "$log" 2>&1; then
    return 0
  fi
  echo "   $name stopped: $(tail -n 1 "$log")"
  rm -rf "${sims:?}/$name"
  return 1
}
echo "== missions"
mission_rows=()
for m in diver_flat diver_sinusoidal diver_coral_reef; do
  for variant in "$m" "${m}_as_published"; do
    key=$(echo "$variant" | tr -d '_')
    if mission "$variant"; then
      mission_rows+=("$sims/$variant")
      flag "ran$key" true
    else
      flag "ran$key" false
      printf '\\newcommand{\\stopped%s}{%s}\n' "$key" "$(tail -n 1 "$sims/$variant.log" | sed 's/^error: //' | escape_tex)" >> "$flags"
    fi
  done
done
mission terrain_fault_scarp
"$reefmap" table --missions "${mission_rows[@]}" --format tex --out "$gen/table_missions.tex"
"$reefmap" table --missions "${mission_rows[@]}" --format macros --name missions --out "$gen/macros_missions.tex"
"$reefmap" table --missions "$sims/terrain_fault_scarp" --format macros --name terrain --out "$gen/macros_terrain.tex"

# --- The comparisons the thesis lacked (section NAME SMALL FULL).
section baseline quickstart.yaml comparison.yaml
# Its runtime and IoU figures, of whichever datasets the config has (the small build: the room
# and the reef; the full build: the sweep's dataset variants).
if [ -d "$build/figures/baseline" ]; then
  for kind in runtime iou; do
    pick=$(ls "$build/figures/baseline/${kind}_"*.png 2> /dev/null | grep -m 1 "_room" || ls "$build/figures/baseline/${kind}_"*.png | head -n 1)
    cp "$pick" "$build/figures/baseline_$kind.png"
    dataset=$(basename "$pick" .png | sed "s/^${kind}_//" | escape_tex)
    printf '\\newcommand{\\baseline%sDataset}{%s}\n' "$kind" "$dataset" >> "$flags"
  done
fi
section drift "" drift.yaml            # 24 runs, about half an hour on 2 cores: full build only
section ablation "" ablation_surfel.yaml  # 120 runs, hours: full build only
# The fusion gain is a column of comparison.yaml's table (noisy segmentation in, fused map out).
if [ "$full" = 1 ] && [ -f "$gen/table_baseline.md" ] && grep -q "fusion gain" "$gen/table_baseline.md"; then
  flag havefusion true
else
  flag havefusion false
  if [ "$full" = 1 ]; then
    note fusion "comparison.yaml's table has no \\emph{fusion gain} column in this checkout; the build leaves the section out."
  else
    note fusion "The fusion gain is a column of the whole sweep \\texttt{comparison.yaml}: it is in the full build only (\\texttt{bash paper/build.sh --full})."
  fi
fi

# Every macros file at once, for the document.
cat "$gen"/macros_*.tex > "$gen/macros.tex"
echo "== latexmk"
( cd paper && latexmk -pdf -interaction=nonstopmode -halt-on-error -file-line-error \
    -output-directory=build reefmap.tex > build/latexmk.log 2>&1 ) || {
  grep -A5 -m5 "^\./\|^!" paper/build/latexmk.log >&2 || tail -n 40 paper/build/latexmk.log >&2
  echo "paper/build.sh: latexmk failed; log in paper/build/latexmk.log" >&2
  exit 1
}
elapsed=$(( $(date +%s) - start ))
echo "written $build/reefmap.pdf ($(pdfinfo "$build/reefmap.pdf" 2>/dev/null | sed -n 's/^Pages: *//p') pages) in ${elapsed} s"
