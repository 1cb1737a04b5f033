#!/usr/bin/env bash
# The part-library benchmark of issue 5: `holdfast batch` over the whole real library
# (../shared/parts/or-datasets, read in place) with the sheet-steel defaults (four round flat-40
# cups, objective hold), once per thread count, each into a fresh output folder. Prints the wall
# time, the median and worst seconds per part (from summary.csv), the verdicts, and checks that
# the summary has one row per DXF face found. Not part of CTest (minutes, not seconds).
#
# Usage: benchmarks/library_batch.sh [BUILD_DIR] [THREADS...]   (default: build, 1 2)
# With HOLDFAST_LIBRARY_STRICT=1 (what .ci/run sets) it also fails when a part is bad input or
# failed, or a row has no reason: the whole real library must import and run.
# Units: ALBANO, BALDACCI, MAO and SWIM are drawn in mm (the defaults' part.face.scale); DAGLI
# and SHIRTS in cm (--scale), as ../shared/parts/README.md says. The BALDACCI hides' quality
# zones (layers zone_*) are material, not holes (--ignore-layer zone_); their defects drawn over
# the hide's edge are cut out of it (the defaults' part.face.subtract_holes).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
shift || true
threads=("$@")
[ ${#threads[@]} -eq 0 ] && threads=(1 2)
lib="$here/../shared/parts/or-datasets"
defaults="$here/instances/defaults/sheet_steel_2mm.json"
# HOLDFAST_LIBRARY_WORK: the folder to write into (default a fresh one under TMPDIR).
work="${HOLDFAST_LIBRARY_WORK:-${TMPDIR:-/tmp}/holdfast_library_bench.$$}"
mkdir -p "$work"
found=$(find "$lib" -name '*.dxf' | wc -l)
echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo); $(uname -srm)"
echo "library: $lib ($found DXF faces)"
declare -A wall
for t in "${threads[@]}"; do
  out="$work/out_t$t"
  start=$(date +%s.%N)
  set +e
  "$build/holdfast" batch "$lib" --out "$out" --defaults "$defaults" --threads "$t" \
    --scale DAGLI=0.01 --scale SHIRTS=0.01 --ignore-layer zone_ --progress none > "$work/stdout_t$t" 2> "$work/stderr_t$t"
  code=$?
  set -e
  end=$(date +%s.%N)
  wall[$t]=$(python3 -c "print($end - $start)")
  python3 - "$out/summary.csv" "$found" "$t" "${wall[$t]}" "$code" <<'PY'
import csv, os, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
found, t, wall, code = int(sys.argv[2]), sys.argv[3], float(sys.argv[4]), sys.argv[5]
secs = sorted(float(r["seconds"]) for r in rows)
worst = max(rows, key=lambda r: float(r["seconds"]))
counts = {}
for r in rows:
    counts[r["status"]] = counts.get(r["status"], 0) + 1
print(f"threads {t}: wall {wall:.1f} s, {len(rows)} rows for {found} faces, exit {code}; "
      f"s/part median {statistics.median(secs):.2f}, worst {secs[-1]:.2f} ({worst['name']}), "
      f"sum {sum(secs):.1f}")
print("  verdicts: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
if len(rows) != found:
    sys.exit(f"summary has {len(rows)} rows for {found} faces")
if os.environ.get("HOLDFAST_LIBRARY_STRICT") == "1":
    bad = [r for r in rows if r["status"] in ("bad_input", "failed")]
    silent = [r for r in rows if r["status"] != "holds" and not r["message"].strip()]
    for r in bad + silent:
        print(f"  {r['name']}: {r['status']}: {r['message']}")
    if bad or silent or code not in ("0", "1"):
        sys.exit(f"strict: {len(bad)} parts bad input or failed, {len(silent)} without a reason, exit {code}")
PY
done
if [ -n "${wall[1]:-}" ] && [ -n "${wall[2]:-}" ]; then
  echo "speed-up 1 -> 2 threads (same run): $(python3 -c "print(f'{${wall[1]} / ${wall[2]}:.2f}')")"
fi
echo "outputs kept in $work"
