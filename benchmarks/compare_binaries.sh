#!/usr/bin/env bash
# Two holdfast binaries on the same whole-program runs, alternated in one session, with the
# median wall time of each and their ratio (new / old):
#   bash benchmarks/compare_binaries.sh OLD_BINARY NEW_BINARY [REPS]
# Runs: analyze of handling_cycle (the trajectory instance), optimize of plate_with_holes with a
# fixed seed, and the bundled part library as a batch on 2 threads. Prints a Markdown table.
set -euo pipefail
old="$(realpath "$1")"
new="$(realpath "$2")"
reps="${3:-5}"
cd "$(dirname "$0")/.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
declare -A cmds=(
  [analyze_handling_cycle]="analyze instances/handling_cycle.json"
  [optimize_plate_with_holes]="optimize instances/plate_with_holes.json --seed 7 --out $work/opt"
  [batch_bundled_library]="batch instances/library --defaults instances/defaults/sheet_steel_2mm.json --threads 2 --progress none --out $work/batch"
)
echo "| run | old median (s) | new median (s) | new / old |"
echo "| --- | --- | --- | --- |"
for name in analyze_handling_cycle optimize_plate_with_holes batch_bundled_library; do
  : > "$work/old.t"
  : > "$work/new.t"
  for ((i = 0; i < reps; ++i)); do
    for which in old new; do
      bin="$old"
      [ "$which" = new ] && bin="$new"
      rm -rf "$work/opt" "$work/batch"
      start=$(date +%s.%N)
      # shellcheck disable=SC2086
      "$bin" ${cmds[$name]} > /dev/null 2>&1 || true
      end=$(date +%s.%N)
      echo "$end - $start" | bc >> "$work/$which.t"
    done
  done
  python3 - "$name" "$work/old.t" "$work/new.t" <<'PY'
import statistics, sys
name, a, b = sys.argv[1], sys.argv[2], sys.argv[3]
o = statistics.median(float(x) for x in open(a))
n = statistics.median(float(x) for x in open(b))
print(f"| {name} | {o:.3f} | {n:.3f} | {n / o:.3f} |")
PY
done
