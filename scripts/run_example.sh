#!/usr/bin/env bash
# Installs the Debian packages, builds, and runs the main job on the bundled default instance:
# the paper's example, evaluated (table on stdout) and swept (CSV and plots in out/paper_example).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/holdfast sweep instances/paper_example.json --out out/paper_example
