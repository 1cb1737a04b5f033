#!/usr/bin/env bash
# Installs the build BUILD into a fresh prefix under WORK, configures and builds this folder's
# program against the installed package (find_package(holdfast CONFIG)), and runs it.
# Usage: run.sh BUILD WORK
set -euo pipefail
build=$1 work=$2
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$work"
mkdir -p "$work"
step() {  # step NAME COMMAND...: runs it, its output in WORK/NAME.log, shown on failure
  local name=$1
  shift
  if ! "$@" >"$work/$name.log" 2>&1; then
    echo "downstream: $name failed:" >&2
    tail -n 40 "$work/$name.log" >&2
    exit 1
  fi
}
# Built with the library's own flags (a sanitizer build's program must link the sanitizers).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
step install cmake --install "$build" --prefix "$work/prefix"
step configure cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE="$(cache CMAKE_BUILD_TYPE)" -DCMAKE_CXX_FLAGS="$(cache CMAKE_CXX_FLAGS)"
step build cmake --build "$work/build"
"$work/build/downstream"
