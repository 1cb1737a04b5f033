#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (-fsanitize=fuzzer,address,undefined)
# in ./build-fuzz and runs each for a bounded time; exits 1 if any target finds a crash, a leak,
# undefined behaviour, an escaped exception or a hang (an input that takes over 10 s).
#   bash scripts/run_fuzz.sh [SECONDS_PER_TARGET]      (default 60; or FUZZ_SECONDS)
# Seeds: tests/bad_input and instances (instance parser), tests/dxf and a few of
# ../shared/parts/or-datasets when present (DXF reader). The corpus grows in
# build-fuzz/corpus/TARGET across runs; a finding is saved as build-fuzz/findings/TARGET-*:
# reproduce it with `build-fuzz/tests/fuzz/TARGET FILE`, then add it to the bad-input corpus
# (tests/bad_input, tests/dxf) with the fix.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-${FUZZ_SECONDS:-60}}"
cxx="${FUZZ_CXX:-clang++-14}"
command -v "$cxx" >/dev/null || { echo "run_fuzz.sh: $cxx not found (bash scripts/setup.sh)" >&2; exit 1; }

# -O1 with assertions (CGAL's preconditions too): a failed precondition is a finding.
cmake -S . -B build-fuzz -DHOLDFAST_FUZZ=ON -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" >/dev/null
cmake --build build-fuzz -j "$(nproc)"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
symbolizer="$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)"
[ -n "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH="$symbolizer"

seeds=build-fuzz/seeds
rm -rf "$seeds"
mkdir -p "$seeds/fuzz_instance" "$seeds/fuzz_dxf" "$seeds/fuzz_face" build-fuzz/findings
cp tests/bad_input/*.json instances/*.json "$seeds/fuzz_instance/"
cp tests/dxf/*.dxf "$seeds/fuzz_dxf/"
if [ -d ../shared/parts/or-datasets ]; then
  # Five small drawings of each data set: real CAD output, without slowing every iteration.
  for d in ../shared/parts/or-datasets/*/; do
    # awk reads to the end (head would leave sort writing into a closed pipe: SIGPIPE, which
    # pipefail turns into the script's failure).
    find "$d" -name '*.dxf' -size -32k | sort | awk 'NR <= 5' |
      while read -r f; do cp "$f" "$seeds/fuzz_dxf/$(basename "$d")_$(basename "$f")"; done
  done
fi

failed=()
for target in fuzz_instance fuzz_dxf fuzz_face; do
  corpus="build-fuzz/corpus/$target"
  mkdir -p "$corpus"
  echo "run_fuzz.sh: $target for ${seconds} s"
  if ! "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$target-" \
      "$corpus" "$seeds/$target" 2>"build-fuzz/$target.log"; then
    failed+=("$target")
    tail -n 60 "build-fuzz/$target.log" >&2
  else
    grep -E '^stat::(number_of_executed_units|peak_rss_mb)|^Done' "build-fuzz/$target.log" || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "run_fuzz.sh: findings in: ${failed[*]} (inputs in build-fuzz/findings/)" >&2
  exit 1
fi
echo "run_fuzz.sh: no findings"
