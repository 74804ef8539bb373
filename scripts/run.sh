#!/usr/bin/env bash
# Quick start, step 1: install what is missing, configure, build plots-run
# (and the two libraries it links, nothing else: the tests and benchmarks
# are scripts/test.sh's), and run the main job. Extra arguments go to
# plots-run (default: the README's main job). The tree is configured as
# scripts/test.sh configures it, so that step 2 builds the rest in the same
# build/ without compiling anything twice. plots-run needs nothing else
# built: from the build tree the library reads data/ (and scripts/ for
# --plot) in the source tree.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PLOTS_BUILD_DIR:-build}

bash scripts/setup.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" --target plots-run --parallel "$(nproc)"

if [ $# -eq 0 ]; then set -- --env island --agent sketch; fi
echo "+ plots-run $*"
exec "$build_dir/apps/plots-run" "$@"
