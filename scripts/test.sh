#!/usr/bin/env bash
# Quick start, step 2: build and run the whole test suite through ctest, then
# build the Python package into .venv and run its tests with pytest.
#   scripts/test.sh              Release build in build/, then the Python package
#   scripts/test.sh --sanitize   AddressSanitizer + UBSan build in build-sanitize/
#                                (C++ only: an instrumented library cannot be
#                                loaded into the distribution's uninstrumented
#                                python3 without preloading the sanitizer
#                                runtime, whose leak report would then be
#                                CPython's own allocations)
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

if [ "${1:-}" != "--sanitize" ]; then
  # The package as users install it (pyproject.toml), with the build tools
  # setup.sh put in .venv; its build tree build/python-* is kept between runs.
  .venv/bin/python -m pip install --quiet --disable-pip-version-check --no-build-isolation .
  # The pytest script, not `python -m pytest`, which would put the working
  # directory on sys.path; `import plots` must be the installed package. The
  # tests compare it with the tools of $build_dir.
  PLOTS_BUILD_DIR="$(cd "$build_dir" && pwd)" .venv/bin/pytest -q python/tests
fi
