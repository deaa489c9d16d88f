#!/bin/sh
# scripts/run_shards.sh, which paper/build.sh and paper/reproduce.sh run their sweeps with: it
# starts one `reefmap run --shard i/N` per shard with the options it is given, waits for all,
# and fails (with every shard's log) when one of them fails.
#   run_shards_test.sh <reefmap binary> <repository root> <work folder>
set -eu
reefmap=$1
root=$2
work=$3
script="$root/scripts/run_shards.sh"
rm -rf "$work"
mkdir -p "$work"

# Every shard runs, with the options passed through (--dry-run: nothing is mapped).
bash "$script" "$reefmap" "$root/experiments/configs/quickstart.yaml" "$work/runs" 2 "$work/ok" \
  --dry-run
for i in 1 2; do
  grep -q "shard $i/2: 3 runs" "$work/ok_$i.log" || { echo "FAIL: shard $i/2 did not run"; cat "$work/ok_$i.log"; exit 1; }
done

# A shard that fails fails the script, and its error reaches stderr.
printf 'experiment: broken\ndatasets: [\n' > "$work/broken.yaml"
if bash "$script" "$reefmap" "$work/broken.yaml" "$work/runs" 2 "$work/bad" 2> "$work/bad.err"; then
  echo "FAIL: run_shards.sh succeeded although every shard failed"; exit 1
fi
grep -q "broken.yaml" "$work/bad.err" || { echo "FAIL: the shard's error is not shown"; cat "$work/bad.err"; exit 1; }
grep -q "run_shards.sh: reefmap run .*broken.yaml failed" "$work/bad.err" ||
  { echo "FAIL: no failure line"; cat "$work/bad.err"; exit 1; }

# A shard count that is not a positive integer is refused before anything runs.
status=0
bash "$script" "$reefmap" "$root/experiments/configs/quickstart.yaml" "$work/runs" 0 "$work/zero" \
  2> "$work/zero.err" || status=$?
[ "$status" = 2 ] || { echo "FAIL: N=0 gave exit status $status, not 2"; exit 1; }
[ ! -e "$work/zero_1.log" ] || { echo "FAIL: N=0 started a shard"; exit 1; }
echo "PASS: run_shards.sh runs every shard and reports a failed one"
