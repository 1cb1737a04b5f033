#!/usr/bin/env bash
# The bundled instances' outputs, for a before/after comparison of a refactor:
#   bash scripts/output_snapshot.sh OLD_BINARY /tmp/before
#   bash scripts/output_snapshot.sh build/holdfast /tmp/after
#   diff -r /tmp/before /tmp/after
# For every instances/*.json: `analyze` (table and --json, with the exit status), `sweep`
# (sweep.csv) and, where the instance has a face, `optimize` with a fixed seed (layout.json, the
# layout's DXF and report.md); and `batch` over instances/library (summary.csv without its seconds
# column, summary.md without its timing lines). Pictures are left out: they are checked by their
# own tests.
set -uo pipefail
bin="$(realpath "$1")"
out="$2"
cd "$(dirname "$0")/.."
rm -rf "$out"
mkdir -p "$out"
work="$(mktemp -d)"
for inst in instances/*.json; do
  name="$(basename "$inst" .json)"
  d="$out/$name"
  mkdir -p "$d"
  "$bin" analyze "$inst" > "$d/analyze.txt" 2>&1
  echo "exit $?" >> "$d/analyze.txt"
  "$bin" analyze --json "$inst" > "$d/analyze.json" 2> "$d/analyze.stderr"
  echo "exit $?" >> "$d/analyze.stderr"
  if "$bin" sweep "$inst" --out "$work/$name.sweep" > "$d/sweep.txt" 2>&1; then :; fi
  sed -i "s|$work|WORK|g" "$d/sweep.txt"
  [ -f "$work/$name.sweep/sweep.csv" ] && cp "$work/$name.sweep/sweep.csv" "$d/sweep.csv"
  if grep -q '"face"' "$inst"; then
    "$bin" optimize "$inst" --out "$work/$name.opt" --seed 7 > "$d/optimize.txt" 2>&1
    echo "exit $?" >> "$d/optimize.txt"
    sed -i "s|$work|WORK|g" "$d/optimize.txt"
    for f in layout.json report.md layout.dxf; do
      [ -f "$work/$name.opt/$f" ] && cp "$work/$name.opt/$f" "$d/$f"
    done
    # dxflib writes an uninitialised handle after group code 340 in its DIMSTYLE table.
    [ -f "$d/layout.dxf" ] && awk 'prev=="340"{$0="HANDLE"} {prev=$1; print}' "$d/layout.dxf" \
      > "$d/layout.dxf.tmp" && mv "$d/layout.dxf.tmp" "$d/layout.dxf"
    [ -f "$d/layout.json" ] && sed -i -E 's/"seconds": [0-9.e+-]+/"seconds": S/g' "$d/layout.json"
    [ -f "$d/report.md" ] && sed -i -E 's/[0-9.]+ s\b/T s/g' "$d/report.md"
  fi
done
"$bin" batch instances/library --out "$work/batch" --defaults instances/defaults/sheet_steel_2mm.json \
  --threads 2 --progress none \
  > "$out/batch.txt" 2>&1
echo "exit $?" >> "$out/batch.txt"
sed -i "s|$work|WORK|g" "$out/batch.txt"
if [ -f "$work/batch/summary.csv" ]; then
  # The seconds column varies from run to run.
  python3 - "$work/batch/summary.csv" > "$out/summary.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
drop = [i for i, h in enumerate(rows[0]) if "second" in h]
w = csv.writer(sys.stdout, lineterminator="\n")
for r in rows:
    w.writerow([c for i, c in enumerate(r) if i not in drop])
EOF
  sed -E 's/[0-9.]+ s\b/T s/g' "$work/batch/summary.md" > "$out/summary.md"
fi
rm -rf "$work"
echo "snapshot in $out"
