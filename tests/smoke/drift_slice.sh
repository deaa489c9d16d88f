#!/bin/sh
# Smoke run of experiments/configs/drift.yaml: its first shard of 12 (the surfel mapper with
# loop closure on the room and on the reef, seed 1) end to end from drifting odometry, then
# checks the printed table: both trajectory columns are there, every cell of them is a finite
# number, and the optimised keyframes are at most half as far off as the odometry.
#   drift_slice.sh <reefmap binary> <repository root> <work folder>
set -eu
reefmap=$1
root=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
"$reefmap" run "$root/experiments/configs/drift.yaml" --shard 1/12 --runs "$work/runs" --quiet \
  > "$work/table.md"
cat "$work/table.md"
# Column order comes from drift.yaml's table block: input ATE, then keyframe ATE.
grep -q '| input ATE \[cm\] ↓ | keyframe ATE \[cm\] ↓ |' "$work/table.md" ||
  { echo "drift table: no input ATE / keyframe ATE columns"; exit 1; }
for dataset in room reef; do
  awk -F'|' -v d="$dataset" '
    function number(cell) { gsub(/[* ]/, "", cell); return cell ~ /^[0-9]+(\.[0-9]+)?$/ ? cell : "" }
    $2 == " " d " " && $3 == " surfel_loops " {
      found = 1
      input = number($4); keyframes = number($5)
      if (input == "" || keyframes == "") { print "drift table: " d ": ATE cells not finite: " $0; exit 1 }
      if (!(keyframes * 2 < input)) { print "drift table: " d ": keyframe ATE " keyframes " cm is not below half the input ATE " input " cm"; exit 1 }
    }
    END { if (!found) { print "drift table: no " d "/surfel_loops row"; exit 1 } }' "$work/table.md"
done
echo "drift smoke: both ATE columns finite, loop closure at most halves the odometry error"
