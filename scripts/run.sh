#!/usr/bin/env bash
# Quick start, step 1: install what is missing, configure, build, and run the
# main job. Extra arguments go to plots-run (default: the README's main job).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${PLOTS_BUILD_DIR:-build}

bash scripts/setup.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"

if [ $# -eq 0 ]; then set -- --env island --agent sketch; fi
echo "+ plots-run $*"
exec "$build_dir/apps/plots-run" "$@"
