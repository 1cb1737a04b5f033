#!/usr/bin/env bash
# Installs the Debian packages, builds, and runs the main job on the bundled default instance:
# the cup layout of a plate with holes optimised (the result printed; layout.json, layout.dxf,
# layout.svg and report.md written to out/plate_with_holes), then the paper's example evaluated
# (table on stdout) and swept (CSV and plots in out/paper_example).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/holdfast optimize instances/plate_with_holes.json --out out/plate_with_holes
./build/holdfast analyze instances/paper_example.json
./build/holdfast sweep instances/paper_example.json --out out/paper_example
