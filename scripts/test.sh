#!/usr/bin/env bash
# Quick start, step 2: build and run the whole test suite through ctest.
#   scripts/test.sh              Release build in build/
#   scripts/test.sh --sanitize   AddressSanitizer + UBSan build in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=${PLOTS_BUILD_DIR:-build}
extra=()
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=${PLOTS_BUILD_DIR:-build-sanitize}
  # -O1 -g1: enough for ASan's reports (functions and lines), and less than
  # half the compile time of RelWithDebInfo on two cores.
  extra=(-DPLOTS_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DPLOTS_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi

bash scripts/setup.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${extra[@]}" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)"
