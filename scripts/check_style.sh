#!/usr/bin/env bash
# The code's layout and static checks, both required clean (.ci/run):
#   clang-format-14 (.clang-format) on every tracked C++ file: no change;
#   clang-tidy-14 (.clang-tidy, every warning an error) on every source of src/ and apps/,
#   with the compile commands of BUILD_DIR (default build; scripts/build.sh makes it).
# Usage: bash scripts/check_style.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
mapfile -t files < <(git ls-files '*.cpp' '*.h')
clang-format-14 --dry-run --Werror "${files[@]}"
echo "check_style.sh: clang-format: ${#files[@]} files clean"
[ -f "$build/compile_commands.json" ] || { echo "check_style.sh: no $build/compile_commands.json (run scripts/build.sh)" >&2; exit 1; }
mapfile -t sources < <(git ls-files 'src/*.cpp' 'apps/*.cpp')
jobs="$(nproc)"
# run-clang-tidy prints every file's command; keep only the diagnostics.
if ! run-clang-tidy-14 -p "$build" -j "$jobs" -quiet "${sources[@]/#/$PWD/}" > "$build/clang-tidy.log" 2>&1; then
  grep -E "(error|warning): " "$build/clang-tidy.log" | sort -u | head -50 >&2
  echo "check_style.sh: clang-tidy found problems (all in $build/clang-tidy.log)" >&2
  exit 1
fi
echo "check_style.sh: clang-tidy: ${#sources[@]} sources clean"
